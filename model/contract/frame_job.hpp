// The host-to-engine contract: what the host hands the engine for one frame (paper 2.4), the tiles
// to deliver to each node and where from, and each node's regions with the tiles it renders in
// them. The SystemC engine consumes exactly this; the host produces it from selection, binning,
// allocation and the tile-cache directory. Plain C++, below both: neither includes the other.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "model/contract/ids.hpp"

namespace we::contract {

// Where a tile a node needs this frame comes from (paper 3.2, appendix 1).
enum class TileSource : std::uint8_t { cache, peer, host };

struct TileDelivery {
  TileId tile;
  TileSource source = TileSource::host;
  NodeId from;  // the peer that forwards it, for TileSource::peer
};

// One tile rendered into one region: its cost inputs for the warp array.
struct TileJob {
  TileId tile;
  std::uint32_t primitive = 0;   // index into the frame's primitives (the host's selection)
  std::uint32_t samples = 256;   // samples of the tile (or segment) that the warp array warps
  std::uint32_t subsamples = 0;  // subsamples it generates in this region (measured or predicted)
};

// The warp array's cycles for a tile (paper 2.2): its warp, then output_cycles for each sample's
// worth of the subsamples it generates, a partial cycle a whole one. The engine times tiles by it
// and the host predicts regions' costs by it for allocation.
struct TileCycles {
  std::uint64_t warp = 0, output = 0, tile_samples = 1;

  std::uint64_t output_of(std::uint64_t subsamples) const {
    return (subsamples * output + tile_samples - 1) / tile_samples;
  }
  std::uint64_t of(std::uint64_t subsamples) const { return warp + output_of(subsamples); }
};

struct RegionJob {
  RegionId region;
  std::vector<TileJob> tiles;
  int quadrant = -1;  // -1: the whole region; 0..3: its top-left, top-right, bottom-left, bottom-right quarter

  // Pixels the reconstruction buffer filters and sends for this job, of a whole region's.
  std::uint64_t pixels(std::uint64_t region_pixels) const { return quadrant < 0 ? region_pixels : region_pixels / 4; }
};

struct NodeJob {
  std::vector<TileDelivery> deliveries;  // tiles arriving this frame (sources: peer or host)
  std::vector<RegionJob> regions;        // rendered in this order
};

struct FrameJob {
  int frame = 0;
  std::vector<NodeJob> nodes;  // one a node
  int regions = 0;             // region jobs in the frame; the frame buffer swaps when all have arrived
};

// How many deliveries come from each source (paper appendix 1's "Host" and "Nodes", and cache hits):
// counted here only, for the host's figures and the engine's.
struct SourceCounts {
  std::size_t host = 0, peer = 0, cache = 0;
  SourceCounts& add(const std::vector<TileDelivery>& deliveries) {
    for (const auto& d : deliveries)
      ++(d.source == TileSource::host ? host : d.source == TileSource::peer ? peer : cache);
    return *this;
  }
};
inline SourceCounts count_sources(const FrameJob& job) {
  SourceCounts c;
  for (const auto& n : job.nodes) c.add(n.deliveries);
  return c;
}

// The host's stream (paper 2.4, timing.md): each node's work list arrives as the command stream it
// is. Node n's items are, for each of its region jobs in order, the job's bin (its command: the
// tiles to warp) and then the deliveries that are not from a cache whose tile the node first uses
// in that job; deliveries no job uses come last. The stream takes the nodes' items round robin
// (each node's k-th item in turn), so every node gets its first bin and tiles early.
struct StreamEntry {
  std::size_t node;
  const TileDelivery* delivery;  // null for a bin
  std::size_t region = 0;        // a bin's region job, an index into the node's regions
};
// Node n's items of the host's stream (host_stream's order).
inline std::vector<StreamEntry> node_stream(const NodeJob& nj, std::size_t n) {
  const std::size_t jobs = nj.regions.size();
  // The deliveries not from a cache, and the first region job that uses each: their tiles in an
  // open-addressing table (a power of two, at least twice their number), probed for each tile job.
  std::vector<std::uint32_t> wanted;  // delivery indices
  for (std::size_t i = 0; i < nj.deliveries.size(); ++i)
    if (nj.deliveries[i].source != TileSource::cache) wanted.push_back(static_cast<std::uint32_t>(i));
  std::size_t size = 16;
  while (size < 2 * wanted.size()) size *= 2;
  constexpr std::uint32_t kFree = ~std::uint32_t{0};
  std::vector<std::uint32_t> table(size, kFree);  // a delivery index, or kFree
  auto slot = [&](std::uint64_t key) { return (key * 0x9E3779B97F4A7C15ull >> 32) & (size - 1); };
  for (std::uint32_t i : wanted) {
    std::size_t h = slot(nj.deliveries[i].tile.key());
    while (table[h] != kFree) h = (h + 1) & (size - 1);
    table[h] = i;
  }
  std::vector<std::size_t> job_of(nj.deliveries.size(), jobs);  // jobs: used by none
  std::size_t left = wanted.size();
  for (std::size_t r = 0; r < jobs && left > 0; ++r)
    for (const TileJob& t : nj.regions[r].tiles) {
      const std::uint64_t key = t.tile.key();
      for (std::size_t h = slot(key); table[h] != kFree; h = (h + 1) & (size - 1))
        if (const std::uint32_t i = table[h]; nj.deliveries[i].tile.key() == key && job_of[i] == jobs) {
          job_of[i] = r;
          --left;
        }
    }
  // Each job's deliveries in the node's delivery order (a counting sort by job).
  std::vector<std::size_t> start(jobs + 2, 0);
  for (std::uint32_t i : wanted) ++start[job_of[i] + 1];
  for (std::size_t r = 0; r <= jobs; ++r) start[r + 1] += start[r];
  std::vector<const TileDelivery*> by_job(wanted.size());
  for (std::size_t i = 0; i < nj.deliveries.size(); ++i)
    if (nj.deliveries[i].source != TileSource::cache) by_job[start[job_of[i]]++] = &nj.deliveries[i];
  std::vector<StreamEntry> items;
  items.reserve(jobs + wanted.size());
  std::size_t next = 0;
  for (std::size_t r = 0; r <= jobs; ++r) {
    if (r < jobs) items.push_back({n, nullptr, r});
    for (const std::size_t end = start[r]; next < end; ++next) items.push_back({n, by_job[next], r});
  }
  return items;
}

inline std::vector<StreamEntry> host_stream(const FrameJob& job) {
  std::vector<std::vector<StreamEntry>> per_node(job.nodes.size());
  std::size_t longest = 0, total = 0;
  for (std::size_t n = 0; n < job.nodes.size(); ++n) {
    per_node[n] = node_stream(job.nodes[n], n);
    longest = std::max(longest, per_node[n].size());
    total += per_node[n].size();
  }
  std::vector<StreamEntry> stream;
  stream.reserve(total);
  for (std::size_t k = 0; k < longest; ++k)
    for (auto& items : per_node)
      if (k < items.size()) stream.push_back(items[k]);
  return stream;
}

// Where the engine's host port gets its frames: one at a time, so a long path never holds more
// than the frame in flight. next() returns null when the path is done; the job stays valid until
// the engine reports the frame done. (FrameStats is the engine's; the host sees only its time.)
// The image detail's functional work is the source's, not the engine's: it renders a frame's
// regions (FrameRenderer) while the engine simulates its timing, and joins them in done().
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const FrameJob* next() = 0;
  virtual void done(const FrameJob& job, double frame_time_s) = 0;
};

// A fixed list of frames.
class FrameList final : public FrameSource {
 public:
  explicit FrameList(const std::vector<FrameJob>& frames) : frames_(frames) {}
  const FrameJob* next() override { return next_ < frames_.size() ? &frames_[next_++] : nullptr; }
  void done(const FrameJob&, double) override {}

 private:
  const std::vector<FrameJob>& frames_;
  std::size_t next_ = 0;
};

}  // namespace we::contract
