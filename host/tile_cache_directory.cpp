// Tile-cache directory: sources of each needed tile, and replacement at the end of a frame.
#include "host/tile_cache_directory.hpp"

#include <stdexcept>
#include <unordered_set>

#include <fmt/format.h>

namespace we::host {

CachePolicy parse_cache_policy(const std::string& name) {
  if (name == "drop_unused") return CachePolicy::drop_unused;
  if (name == "lru") return CachePolicy::lru;
  throw std::invalid_argument(fmt::format("host.cache_policy: '{}' is not a cache policy", name));
}

TileCacheDirectory::TileCacheDirectory(int nodes, CachePolicy policy, std::size_t capacity_tiles)
    : nodes_(nodes), policy_(policy), capacity_(capacity_tiles), caches_(static_cast<std::size_t>(nodes)) {}

void TileCacheDirectory::touch(NodeCache& c, TileId t) {
  if (auto it = c.where.find(t); it != c.where.end()) c.lru.erase(it->second);
  c.lru.push_front(t);
  c.where[t] = c.lru.begin();
}

bool TileCacheDirectory::holds(NodeId n, TileId t) const {
  return caches_[static_cast<std::size_t>(n.value)].where.count(t) != 0;
}

std::size_t TileCacheDirectory::resident(NodeId n) const { return caches_[static_cast<std::size_t>(n.value)].lru.size(); }

FrameTraffic TileCacheDirectory::resolve_frame(const std::vector<std::vector<TileId>>& needs) {
  if (static_cast<int>(needs.size()) != nodes_)
    throw std::invalid_argument(fmt::format("tile needs for {} nodes, directory has {}", needs.size(), nodes_));
  FrameTraffic t;
  t.by_node.resize(needs.size());
  // Holders at the start of the frame, plus nodes that received a tile earlier in this frame.
  std::unordered_map<TileId, std::vector<int>> holders;
  for (int n = 0; n < nodes_; ++n)
    for (TileId id : caches_[static_cast<std::size_t>(n)].lru) holders[id].push_back(n);

  for (int n = 0; n < nodes_; ++n) {
    for (TileId id : needs[static_cast<std::size_t>(n)]) {
      TileDelivery d{id, TileSource::host, NodeId()};
      auto h = holders.find(id);
      if (holds(NodeId(n), id)) {
        d.source = TileSource::cache;
        ++t.cache_hits;
      } else if (h != holders.end() && !h->second.empty()) {
        // Nearest upstream holder: the ring runs n-1 -> n, so the fewest hops come from the
        // holder with the smallest (n - holder) mod nodes.
        int best = h->second.front();
        for (int k : h->second)
          if ((n - k + nodes_) % nodes_ < (n - best + nodes_) % nodes_) best = k;
        d.source = TileSource::peer;
        d.from = NodeId(best);
        ++t.peer_tiles;
        h->second.push_back(n);
      } else {
        ++t.host_tiles;
        holders[id].push_back(n);
      }
      t.by_node[static_cast<std::size_t>(n)].push_back(d);
    }
  }

  for (int n = 0; n < nodes_; ++n) {
    NodeCache& c = caches_[static_cast<std::size_t>(n)];
    if (policy_ == CachePolicy::drop_unused) {
      c.lru.clear();
      c.where.clear();
    }
    for (TileId id : needs[static_cast<std::size_t>(n)]) touch(c, id);
    while (c.lru.size() > capacity_) {
      c.where.erase(c.lru.back());
      c.lru.pop_back();
    }
  }
  return t;
}

}  // namespace we::host
