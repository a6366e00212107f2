// The host's directory of which node's tile cache holds which tile (paper 2.4, 3.2): for every
// tile a node needs in a frame it says whether it is resident, comes from a peer over the ring, or
// from the host over AGP, and it applies the replacement policy at the end of the frame.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model/contract/frame_job.hpp"

namespace we::host {

struct FrameTraffic {
  std::vector<std::vector<contract::TileDelivery>> by_node;  // in the order each node needs them
  std::size_t host_tiles = 0;                                // tiles sent by the host (paper appendix 1: "Host")
  std::size_t peer_tiles = 0;                                // tiles forwarded node to node ("Nodes")
  std::size_t cache_hits = 0;
};

enum class CachePolicy { drop_unused, lru };
CachePolicy parse_cache_policy(const std::string& name);  // throws std::invalid_argument

// A hash map from 64-bit tile keys to 64-bit values, open addressing with linear probing: no
// allocation per entry, and clear() keeps the table (the directory refills its maps every frame).
class TileKeyMap {
 public:
  const std::uint64_t* find(std::uint64_t key) const;
  // The key's value, inserted as `value` if absent; second: whether it was inserted.
  std::pair<std::uint64_t*, bool> try_emplace(std::uint64_t key, std::uint64_t value);
  std::uint64_t& operator[](std::uint64_t key) { return *try_emplace(key, 0).first; }
  void erase(std::uint64_t key);
  void clear();
  void reserve(std::size_t entries);
  std::size_t size() const { return size_; }
  template <class F>
  void for_each(F f) const {  // f(key, value), in table order
    for (std::size_t i = 0; i < used_.size(); ++i)
      if (used_[i]) f(keys_[i], values_[i]);
  }

 private:
  std::size_t home(std::uint64_t key) const;
  void grow(std::size_t slots);

  std::vector<std::uint64_t> keys_, values_;
  std::vector<std::uint8_t> used_;
  std::size_t size_ = 0;
};

class TileCacheDirectory {
 public:
  // capacity_tiles bounds each node's cache under lru; drop_unused keeps exactly last frame's tiles.
  TileCacheDirectory(int nodes, CachePolicy policy, std::size_t capacity_tiles);

  // needs[n] lists the distinct tiles node n renders this frame. A tile no cache holds comes from
  // the host once, to the first node (in node order) that needs it; later nodes needing it this
  // frame get it from the nearest upstream holder on the ring.
  FrameTraffic resolve_frame(const std::vector<std::vector<contract::TileId>>& needs);

  bool holds(contract::NodeId n, contract::TileId t) const;
  std::size_t resident(contract::NodeId n) const;

 private:
  // A node's cache: each resident tile's key and when it was last used (a count of uses over all
  // nodes, so the least recently used is the smallest).
  using NodeCache = TileKeyMap;

  int nodes_;
  CachePolicy policy_;
  std::size_t capacity_;
  std::vector<NodeCache> caches_;
  std::uint64_t uses_ = 0;
  // resolve_frame's scratch, kept across frames: a tile's slot among the frame's holder bits, and the bits.
  TileKeyMap slot_;
  std::vector<std::uint64_t> bits_;
};

}  // namespace we::host
