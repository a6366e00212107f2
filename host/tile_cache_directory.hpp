// The host's directory of which node's tile cache holds which tile (paper 2.4, 3.2): for every
// tile a node needs in a frame it says whether it is resident, comes from a peer over the ring, or
// from the host over AGP, and it applies the replacement policy at the end of the frame.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "host/ids.hpp"

namespace we::host {

enum class TileSource : std::uint8_t { cache, peer, host };

struct TileDelivery {
  TileId tile;
  TileSource source = TileSource::host;
  NodeId from;  // the peer that forwards it, for TileSource::peer
};

struct FrameTraffic {
  std::vector<std::vector<TileDelivery>> by_node;  // in the order each node needs them
  std::size_t host_tiles = 0;  // tiles sent by the host (paper appendix 1: "Host")
  std::size_t peer_tiles = 0;  // tiles forwarded node to node ("Nodes")
  std::size_t cache_hits = 0;
};

enum class CachePolicy { drop_unused, lru };
CachePolicy parse_cache_policy(const std::string& name);  // throws std::invalid_argument

class TileCacheDirectory {
 public:
  // capacity_tiles bounds each node's cache under lru; drop_unused keeps exactly last frame's tiles.
  TileCacheDirectory(int nodes, CachePolicy policy, std::size_t capacity_tiles);

  // needs[n] lists the distinct tiles node n renders this frame. A tile no cache holds comes from
  // the host once, to the first node (in node order) that needs it; later nodes needing it this
  // frame get it from the nearest upstream holder on the ring.
  FrameTraffic resolve_frame(const std::vector<std::vector<TileId>>& needs);

  bool holds(NodeId n, TileId t) const;
  std::size_t resident(NodeId n) const;

 private:
  // A node's cache: each resident tile's key and when it was last used (a count of uses over all
  // nodes, so the least recently used is the smallest).
  using NodeCache = std::unordered_map<std::uint64_t, std::uint64_t>;

  int nodes_;
  CachePolicy policy_;
  std::size_t capacity_;
  std::vector<NodeCache> caches_;
  std::uint64_t uses_ = 0;
};

}  // namespace we::host
