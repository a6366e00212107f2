// Closed-form frame timing: every transfer on an idle resource, then a roofline.
#include "model/engine/analytic_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <unordered_map>
#include <utility>

#include "model/engine/host_port.hpp"
#include "model/engine/interconnect/link_timing.hpp"
#include "model/engine/node/warp_array.hpp"

namespace we::model {
using sc_core::sc_time;

std::vector<FrameStats> simulate_analytic(const EngineParams& p, contract::FrameSource& frames) {
  const int nodes = p.nodes;
  const int stops = nodes + 2, fb_stop = nodes + 1;
  const CycleModel cycles(p);
  const std::uint64_t tile_bytes = p.tile_bytes, region_pixels = p.region_pixels;
  const double bytes_per_pixel = p.pixel_bytes;
  // Uncontended links: each call is an idle link, as at lt.
  LinkTiming agp(p.agp_bandwidth, p.agp_latency);
  LinkTiming ring(p.ring_bandwidth, p.ring_hop_latency);
  LinkTiming cache(p.tile_cache_bandwidth, sc_core::SC_ZERO_TIME);
  const bool warp_reads = p.warp_reads;
  const double cpp = p.reconstruction_cycles_per_pixel, clock = p.clock_hz;
  auto hops = [&](int from, int to) { return (to - from + stops) % stops; };
  // A ring trip: each hop serializes the message and adds its latency (store and forward).
  auto ring_trip = [&](int from, int to, std::uint64_t bytes) {
    sc_time t = sc_core::SC_ZERO_TIME;
    for (int h = 0; h < hops(from, to); ++h) t += ring.serialization(bytes) + ring.latency();
    return t;
  };

  std::vector<FrameStats> out;
  sc_time t0 = sc_core::SC_ZERO_TIME;
  while (const contract::FrameJob* next = frames.next()) {
    const contract::FrameJob& job = *next;
    FrameStats st;
    st.frame = job.frame;
    st.nodes.resize(static_cast<std::size_t>(nodes));
    for (const auto& name : link_names(nodes)) st.links.push_back({name, 0, 0, 0, std::nullopt});
    // A transfer on link_names()'s k-th resource.
    auto use = [&](std::size_t k, std::uint64_t bytes, const sc_time& ser) {
      st.links[k].busy_s += ser.to_seconds();
      st.links[k].bytes += bytes;
      ++st.links[k].transfers;
    };
    const auto port = [stops](int n) { return static_cast<std::size_t>(1 + stops + n); };
    auto ring_use = [&](int from, int to, std::uint64_t bytes) {
      for (int s = from; s != to; s = (s + 1) % stops)
        use(static_cast<std::size_t>(1 + s), bytes, ring.serialization(bytes));
    };

    // The host's stream, in the host port's round-robin order: when each region job's bin is at
    // its node, and when each tile is in its cache.
    struct Arrival {
      sc_time at;
      contract::TileSource source;
    };
    std::vector<std::unordered_map<contract::TileId, Arrival>> arrival(static_cast<std::size_t>(nodes));
    std::vector<std::vector<sc_time>> bin_at(static_cast<std::size_t>(nodes));
    for (int n = 0; n < nodes; ++n)
      bin_at[static_cast<std::size_t>(n)].resize(job.nodes[static_cast<std::size_t>(n)].regions.size());
    const contract::SourceCounts sources = contract::count_sources(job);
    st.host_tiles = sources.host;
    st.peer_tiles = sources.peer;
    sc_time host_t = t0;
    for (const contract::StreamEntry& e : contract::host_stream(job)) {
      const int n = static_cast<int>(e.node);
      const int dst = n + 1;
      const contract::TileDelivery* d = e.delivery;
      const std::uint64_t bytes = !d ? p.bin_bytes(job.nodes[e.node].regions[e.region])
                                  : d->source == contract::TileSource::host
                                      ? tile_bytes
                                      : static_cast<std::uint64_t>(p.forward_request_bytes);
      sc_time at = host_t + agp.serialization(bytes) + agp.latency();
      use(0, bytes, agp.serialization(bytes));
      host_t += agp.serialization(bytes);
      if (!d) {  // to the warp array's work list
        bin_at[e.node][e.region] = at + ring_trip(0, dst, bytes);
        ring_use(0, dst, bytes);
        continue;
      }
      if (d->source == contract::TileSource::host) {
        at += ring_trip(0, dst, tile_bytes);
        ring_use(0, dst, tile_bytes);
      } else {
        const int peer = d->from.value + 1;
        at += ring_trip(0, peer, bytes);
        ring_use(0, peer, bytes);
        at += cache.serialization(tile_bytes);  // the peer reads it from its cache
        use(port(peer - 1), tile_bytes, cache.serialization(tile_bytes));
        at += ring_trip(peer, dst, tile_bytes);
        ring_use(peer, dst, tile_bytes);
      }
      at += cache.serialization(tile_bytes);  // written into the node's cache
      use(port(n), tile_bytes, cache.serialization(tile_bytes));
      arrival[static_cast<std::size_t>(n)][d->tile] = {at, d->source};
    }

    // Each node's regions, then its reconstruction buffer and the pixels' trip to the frame buffer.
    sc_time swap = t0;
    for (int n = 0; n < nodes; ++n) {
      NodeFrameStats& ns = st.nodes[static_cast<std::size_t>(n)];
      const auto& nj = job.nodes[static_cast<std::size_t>(n)];
      sc_time t = t0, rb_free = sc_core::SC_ZERO_TIME, warp_start = t0;
      for (std::size_t r = 0; r < nj.regions.size(); ++r) {
        const contract::RegionJob& region = nj.regions[r];
        const sc_time bin = bin_at[static_cast<std::size_t>(n)][r];  // the job starts with its bin
        if (bin > t) {
          ns.stall_host_s += (bin - t).to_seconds();
          t = bin;
        }
        for (const auto& tile : region.tiles) {
          sc_time ready = bin;
          if (auto it = arrival[static_cast<std::size_t>(n)].find(tile.tile);
              it != arrival[static_cast<std::size_t>(n)].end()) {
            ready = std::max(bin, it->second.at);
            if (ready > t) {
              (it->second.source == contract::TileSource::host ? ns.stall_host_s : ns.stall_peer_s) +=
                  (ready - t).to_seconds();
            }
          }
          sc_time ok = ready;
          if (warp_reads) {  // loaded while the tile before is warped
            ok = std::max(ready, warp_start) + cache.serialization(tile_bytes);
            use(port(n), tile_bytes, cache.serialization(tile_bytes));
            if (ok > std::max(t, ready)) ns.stall_cache_s += (ok - std::max(t, ready)).to_seconds();
          }
          t = std::max(t, ok);
          warp_start = t;
          const sc_time w = cycles.time(tile);
          ns.warp_s += w.to_seconds();
          t += w;
          ++ns.tiles;
          ns.subsamples += tile.subsamples;
        }
        const sc_time start = t > rb_free ? t : rb_free;
        ns.stall_buffer_s += (start - t).to_seconds();
        t = start;
        const std::uint64_t pixels = region.pixels(region_pixels);
        const auto pixel_bytes = static_cast<std::uint64_t>(static_cast<double>(pixels) * bytes_per_pixel);
        const sc_time f = kernel_time(static_cast<double>(pixels) * cpp / clock);
        rb_free = start + f;
        ns.reconstruction_busy_s += f.to_seconds();
        swap = std::max(swap, rb_free + ring_trip(n + 1, fb_stop, pixel_bytes));
        ring_use(n + 1, fb_stop, pixel_bytes);
        ++ns.regions;
      }
      ns.finish_s = (t - t0).to_seconds();
    }
    sum_links(st);
    sc_time end = std::max(swap, host_t);  // the next frame starts when both are done
    st.frame_time_s = (end - t0).to_seconds();
    name_bottleneck(st);
    if (apply_roofline(st)) end = t0 + kernel_time(st.frame_time_s);
    frames.done(job, st.frame_time_s);
    out.push_back(std::move(st));
    t0 = end;
  }
  return out;
}

}  // namespace we::model
