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

namespace {

// One frame in closed form: the host's stream first (when each region job's bin and each tile is
// at its node, every link idle), then each node's regions against those times, then the roofline.
class ClosedFormFrame {
 public:
  ClosedFormFrame(const EngineParams& p, const contract::FrameJob& job, sc_time t0)
      : p_(p),
        job_(job),
        t0_(t0),
        nodes_(p.nodes),
        stops_(p.nodes + 2),
        cycles_(p),
        agp_(p.agp_bandwidth, p.agp_latency),
        ring_(p.ring_bandwidth, p.ring_hop_latency),
        cache_(p.tile_cache_bandwidth, sc_core::SC_ZERO_TIME),
        tile_access_(cache_.serialization(p.tile_bytes)),
        arrival_(std::size_t(nodes_)),
        bin_at_(std::size_t(nodes_)) {
    st_.frame = job.frame;
    st_.nodes.resize(std::size_t(nodes_));
    for (const auto& name : link_names(nodes_)) st_.links.push_back({name, 0, 0, 0, std::nullopt});
    for (int n = 0; n < nodes_; ++n) bin_at_[std::size_t(n)].resize(job.nodes[std::size_t(n)].regions.size());
    const contract::SourceCounts sources = contract::count_sources(job);
    st_.host_tiles = sources.host;
    st_.peer_tiles = sources.peer;
  }

  // The frame's stats and when the next frame starts.
  std::pair<FrameStats, sc_time> run() {
    const sc_time host_end = stream_host();
    sc_time swap = t0_;
    for (int n = 0; n < nodes_; ++n) swap = std::max(swap, run_node(n));
    sum_links(st_);
    sc_time end = std::max(swap, host_end);  // the next frame starts when both are done
    st_.frame_time_s = (end - t0_).to_seconds();
    name_bottleneck(st_);
    if (apply_roofline(st_)) end = t0_ + kernel_time(st_.frame_time_s);
    return {std::move(st_), end};
  }

 private:
  struct Arrival {
    sc_time at;
    contract::TileSource source;
  };

  // The host's stream in the host port's round-robin order; returns when AGP has sent it all.
  sc_time stream_host() {
    sc_time host_t = t0_;
    for (const contract::StreamEntry& e : contract::host_stream(job_)) {
      const contract::TileDelivery* d = e.delivery;
      const std::uint64_t bytes = !d ? p_.bin_bytes(job_.nodes[e.node].regions[e.region])
                                  : d->source == contract::TileSource::host
                                      ? p_.tile_bytes
                                      : static_cast<std::uint64_t>(p_.forward_request_bytes);
      const sc_time ser = agp_.serialization(bytes), at = host_t + ser + agp_.latency();
      use(0, bytes, ser);
      host_t += ser;
      const int dst = static_cast<int>(e.node) + 1;
      if (!d) {  // to the warp array's work list
        bin_at_[e.node][e.region] = at + ring_trip(0, dst, bytes);
        ring_use(0, dst, bytes);
      } else {
        arrival_[e.node][d->tile] = {deliver(*d, dst, bytes, at), d->source};
      }
    }
    return host_t;
  }

  // When a tile (or its forward request, `bytes`, off AGP at `at`) is written into stop dst's cache.
  sc_time deliver(const contract::TileDelivery& d, int dst, std::uint64_t bytes, sc_time at) {
    const std::uint64_t tile_bytes = p_.tile_bytes;
    if (d.source == contract::TileSource::host) {
      at += ring_trip(0, dst, tile_bytes);
      ring_use(0, dst, tile_bytes);
    } else {
      const int peer = d.from.value + 1;
      at += ring_trip(0, peer, bytes);
      ring_use(0, peer, bytes);
      at += tile_access_;  // the peer reads it from its cache
      use(port(peer - 1), tile_bytes, tile_access_);
      at += ring_trip(peer, dst, tile_bytes);
      ring_use(peer, dst, tile_bytes);
    }
    at += tile_access_;  // written into the node's cache
    use(port(dst - 1), tile_bytes, tile_access_);
    return at;
  }

  // Node n's regions, then its reconstruction buffer; returns when its last pixels reach the
  // frame buffer.
  sc_time run_node(int n) {
    NodeFrameStats& ns = st_.nodes[std::size_t(n)];
    const auto& nj = job_.nodes[std::size_t(n)];
    sc_time t = t0_, rb_free = sc_core::SC_ZERO_TIME, warp_start = t0_, swap = t0_;
    for (std::size_t r = 0; r < nj.regions.size(); ++r) {
      const contract::RegionJob& region = nj.regions[r];
      const sc_time bin = bin_at_[std::size_t(n)][r];  // the job starts with its bin
      if (bin > t) {
        ns.stall_host_s += (bin - t).to_seconds();
        t = bin;
      }
      for (const auto& tile : region.tiles) warp(n, tile, bin, t, warp_start, ns);
      const sc_time start = t > rb_free ? t : rb_free;
      ns.stall_buffer_s += (start - t).to_seconds();
      t = start;
      const std::uint64_t pixels = region.pixels(p_.region_pixels);
      const auto pixel_bytes = static_cast<std::uint64_t>(static_cast<double>(pixels) * p_.pixel_bytes);
      const sc_time f = kernel_time(static_cast<double>(pixels) * p_.reconstruction_cycles_per_pixel / p_.clock_hz);
      rb_free = start + f;
      ns.reconstruction_busy_s += f.to_seconds();
      swap = std::max(swap, rb_free + ring_trip(n + 1, nodes_ + 1, pixel_bytes));
      ring_use(n + 1, nodes_ + 1, pixel_bytes);
      ++ns.regions;
    }
    ns.finish_s = (t - t0_).to_seconds();
    return swap;
  }

  // One tile on node n's warp array, its region's bin in at `bin`: waits for the tile (and, with
  // warp reads, its load while the tile before is warped), then warps it; t is the array's time.
  void warp(int n, const contract::TileJob& tile, sc_time bin, sc_time& t, sc_time& warp_start, NodeFrameStats& ns) {
    sc_time ready = bin;
    auto& arrivals = arrival_[std::size_t(n)];
    if (auto it = arrivals.find(tile.tile); it != arrivals.end()) {
      ready = std::max(bin, it->second.at);
      if (ready > t)
        (it->second.source == contract::TileSource::host ? ns.stall_host_s : ns.stall_peer_s) +=
            (ready - t).to_seconds();
    }
    sc_time ok = ready;
    if (p_.warp_reads) {
      ok = std::max(ready, warp_start) + tile_access_;
      use(port(n), p_.tile_bytes, tile_access_);
      if (ok > std::max(t, ready)) ns.stall_cache_s += (ok - std::max(t, ready)).to_seconds();
    }
    t = std::max(t, ok);
    warp_start = t;
    const sc_time w = cycles_.time(tile);
    ns.warp_s += w.to_seconds();
    t += w;
    ++ns.tiles;
    ns.subsamples += tile.subsamples;
  }

  int hops(int from, int to) const { return (to - from + stops_) % stops_; }
  // A ring trip: each hop serializes the message and adds its latency (store and forward).
  sc_time ring_trip(int from, int to, std::uint64_t bytes) const {
    const sc_time hop = ring_.serialization(bytes) + ring_.latency();
    sc_time t = sc_core::SC_ZERO_TIME;
    for (int h = 0; h < hops(from, to); ++h) t += hop;
    return t;
  }
  // A transfer on link_names()'s k-th resource.
  void use(std::size_t k, std::uint64_t bytes, const sc_time& ser) {
    st_.links[k].busy_s += ser.to_seconds();
    st_.links[k].bytes += bytes;
    ++st_.links[k].transfers;
  }
  void ring_use(int from, int to, std::uint64_t bytes) {
    const sc_time ser = ring_.serialization(bytes);
    for (int s = from; s != to; s = (s + 1) % stops_) use(std::size_t(1 + s), bytes, ser);
  }
  std::size_t port(int n) const { return std::size_t(1 + stops_ + n); }  // node n's tile-cache port

  const EngineParams& p_;
  const contract::FrameJob& job_;
  const sc_time t0_;
  const int nodes_, stops_;
  const CycleModel cycles_;
  const LinkTiming agp_, ring_, cache_;  // uncontended: each call is an idle link, as at lt
  const sc_time tile_access_;            // a tile's read or write at a tile-cache port
  FrameStats st_;
  std::vector<std::unordered_map<contract::TileId, Arrival>> arrival_;  // a node's tiles: in its cache when
  std::vector<std::vector<sc_time>> bin_at_;                            // a node's region jobs: bin at the node
};

}  // namespace

std::vector<FrameStats> simulate_analytic(const EngineParams& p, contract::FrameSource& frames) {
  std::vector<FrameStats> out;
  sc_time t0 = sc_core::SC_ZERO_TIME;
  while (const contract::FrameJob* job = frames.next()) {
    auto [st, end] = ClosedFormFrame(p, *job, t0).run();
    frames.done(*job, st.frame_time_s);
    out.push_back(std::move(st));
    t0 = end;
  }
  return out;
}

}  // namespace we::model
