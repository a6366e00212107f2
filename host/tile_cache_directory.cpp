// Tile-cache directory: sources of each needed tile, and replacement at the end of a frame.
#include "host/tile_cache_directory.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace we::host {

CachePolicy parse_cache_policy(const std::string& name) {
  if (name == "drop_unused") return CachePolicy::drop_unused;
  if (name == "lru") return CachePolicy::lru;
  throw std::invalid_argument(fmt::format("host.cache_policy: '{}' is not a cache policy", name));
}

TileCacheDirectory::TileCacheDirectory(int nodes, CachePolicy policy, std::size_t capacity_tiles)
    : nodes_(nodes), policy_(policy), capacity_(capacity_tiles), caches_(static_cast<std::size_t>(nodes)) {}

bool TileCacheDirectory::holds(NodeId n, TileId t) const {
  return caches_[static_cast<std::size_t>(n.value)].count(t.key()) != 0;
}

std::size_t TileCacheDirectory::resident(NodeId n) const { return caches_[static_cast<std::size_t>(n.value)].size(); }

FrameTraffic TileCacheDirectory::resolve_frame(const std::vector<std::vector<TileId>>& needs) {
  if (static_cast<int>(needs.size()) != nodes_)
    throw std::invalid_argument(fmt::format("tile needs for {} nodes, directory has {}", needs.size(), nodes_));
  FrameTraffic t;
  t.by_node.resize(needs.size());
  // Holders at the start of the frame, plus nodes that received a tile earlier in this frame: a
  // bit a node, `words` 64-bit words a tile, the tile's words at slot[tile] x words.
  const std::size_t words = (static_cast<std::size_t>(nodes_) + 63) / 64;
  std::unordered_map<std::uint64_t, std::uint32_t> slot;
  std::vector<std::uint64_t> bits;
  std::size_t expected = 0;
  for (int n = 0; n < nodes_; ++n) expected += caches_[static_cast<std::size_t>(n)].size() + needs[static_cast<std::size_t>(n)].size();
  slot.reserve(expected);
  auto holders_of = [&](std::uint64_t key) {  // the tile's words, made empty if new
    const auto [it, added] = slot.try_emplace(key, static_cast<std::uint32_t>(bits.size() / words));
    if (added) bits.resize(bits.size() + words, 0);
    return &bits[it->second * words];
  };
  auto set = [](std::uint64_t* h, int n) { h[n / 64] |= std::uint64_t{1} << (n % 64); };
  auto has = [](const std::uint64_t* h, int n) { return (h[n / 64] >> (n % 64)) & 1; };
  for (int n = 0; n < nodes_; ++n)
    for (const auto& [key, used] : caches_[static_cast<std::size_t>(n)]) set(holders_of(key), n);

  for (int n = 0; n < nodes_; ++n) {
    auto& out = t.by_node[static_cast<std::size_t>(n)];
    out.reserve(needs[static_cast<std::size_t>(n)].size());
    for (TileId id : needs[static_cast<std::size_t>(n)]) {
      TileDelivery d{id, TileSource::host, NodeId()};
      if (holds(NodeId(n), id)) {
        d.source = TileSource::cache;
        ++t.cache_hits;
      } else {
        std::uint64_t* h = holders_of(id.key());
        // Nearest upstream holder: the ring runs n-1 -> n, so the fewest hops come from the
        // holder with the smallest (n - holder) mod nodes.
        for (int hops = 1; hops < nodes_; ++hops)
          if (const int k = (n - hops + nodes_) % nodes_; has(h, k)) {
            d.source = TileSource::peer;
            d.from = NodeId(k);
            break;
          }
        ++(d.source == TileSource::peer ? t.peer_tiles : t.host_tiles);
        set(h, n);
      }
      out.push_back(d);
    }
  }

  for (int n = 0; n < nodes_; ++n) {
    NodeCache& c = caches_[static_cast<std::size_t>(n)];
    if (policy_ == CachePolicy::drop_unused) c.clear();
    for (TileId id : needs[static_cast<std::size_t>(n)]) c[id.key()] = ++uses_;
    if (c.size() > capacity_) {  // the least recently used go
      std::vector<std::pair<std::uint64_t, std::uint64_t>> by_use;  // (last use, key)
      by_use.reserve(c.size());
      for (const auto& [key, used] : c) by_use.emplace_back(used, key);
      const auto cut = by_use.begin() + static_cast<std::ptrdiff_t>(by_use.size() - capacity_);
      std::nth_element(by_use.begin(), cut, by_use.end());
      for (auto it = by_use.begin(); it != cut; ++it) c.erase(it->second);
    }
  }
  return t;
}

}  // namespace we::host
