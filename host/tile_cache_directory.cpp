// Tile-cache directory: sources of each needed tile, and replacement at the end of a frame.
#include "host/tile_cache_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace we::host {

CachePolicy parse_cache_policy(const std::string& name) {
  if (name == "drop_unused") return CachePolicy::drop_unused;
  if (name == "lru") return CachePolicy::lru;
  throw std::invalid_argument(fmt::format("host.cache_policy: '{}' is not a cache policy", name));
}

std::size_t TileKeyMap::home(std::uint64_t key) const {
  // splitmix64's finalizer: neighbouring tiles' keys land far apart.
  key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ull;
  key = (key ^ (key >> 27)) * 0x94d049bb133111ebull;
  return static_cast<std::size_t>(key ^ (key >> 31)) & (used_.size() - 1);
}

void TileKeyMap::grow(std::size_t slots) {
  std::vector<std::uint64_t> keys = std::move(keys_), values = std::move(values_);
  std::vector<std::uint8_t> used = std::move(used_);
  keys_.assign(slots, 0);
  values_.assign(slots, 0);
  used_.assign(slots, 0);
  size_ = 0;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) try_emplace(keys[i], values[i]);
}

void TileKeyMap::reserve(std::size_t entries) {
  std::size_t slots = 16;
  while (slots < 2 * entries) slots *= 2;  // at most half full
  if (slots > used_.size()) grow(slots);
}

const std::uint64_t* TileKeyMap::find(std::uint64_t key) const {
  if (size_ == 0) return nullptr;
  for (std::size_t i = home(key);; i = (i + 1) & (used_.size() - 1)) {
    if (!used_[i]) return nullptr;
    if (keys_[i] == key) return &values_[i];
  }
}

std::pair<std::uint64_t*, bool> TileKeyMap::try_emplace(std::uint64_t key, std::uint64_t value) {
  if (2 * (size_ + 1) > used_.size()) reserve(size_ + 1);
  std::size_t i = home(key);
  for (; used_[i]; i = (i + 1) & (used_.size() - 1))
    if (keys_[i] == key) return {&values_[i], false};
  used_[i] = 1, keys_[i] = key, values_[i] = value;
  ++size_;
  return {&values_[i], true};
}

void TileKeyMap::erase(std::uint64_t key) {
  if (size_ == 0) return;
  const std::size_t mask = used_.size() - 1;
  std::size_t i = home(key);
  for (; used_[i]; i = (i + 1) & mask)
    if (keys_[i] == key) break;
  if (!used_[i]) return;
  used_[i] = 0;
  --size_;
  // Backward shift: an entry after the hole moves into it unless its home lies cyclically in
  // (hole, entry], so every entry stays reachable from its home without tombstones.
  for (std::size_t j = (i + 1) & mask; used_[j]; j = (j + 1) & mask) {
    const std::size_t k = home(keys_[j]);
    const bool stays = i <= j ? (i < k && k <= j) : (i < k || k <= j);
    if (stays) continue;
    keys_[i] = keys_[j], values_[i] = values_[j], used_[i] = 1;
    used_[j] = 0;
    i = j;
  }
}

void TileKeyMap::clear() {
  std::fill(used_.begin(), used_.end(), 0);
  size_ = 0;
}

TileCacheDirectory::TileCacheDirectory(int nodes, CachePolicy policy, std::size_t capacity_tiles)
    : nodes_(nodes), policy_(policy), capacity_(capacity_tiles), caches_(static_cast<std::size_t>(nodes)) {}

bool TileCacheDirectory::holds(contract::NodeId n, contract::TileId t) const {
  return caches_[static_cast<std::size_t>(n.value)].find(t.key()) != nullptr;
}

std::size_t TileCacheDirectory::resident(contract::NodeId n) const {
  return caches_[static_cast<std::size_t>(n.value)].size();
}

FrameTraffic TileCacheDirectory::resolve_frame(const std::vector<std::vector<contract::TileId>>& needs) {
  if (static_cast<int>(needs.size()) != nodes_)
    throw std::invalid_argument(fmt::format("tile needs for {} nodes, directory has {}", needs.size(), nodes_));
  FrameTraffic t;
  t.by_node.resize(needs.size());
  // Nodes that received a tile earlier in this frame (the caches hold the frame's start): a bit a
  // node, `words` 64-bit words a tile, the tile's words at slot[tile] x words. Only missed tiles
  // get words, so a frame costs its needs, not the caches' contents.
  const std::size_t words = (static_cast<std::size_t>(nodes_) + 63) / 64;
  TileKeyMap& slot = slot_;
  slot.clear();
  std::vector<std::uint64_t>& bits = bits_;
  bits.clear();
  auto received_by = [&](std::uint64_t key) {  // the tile's words, made empty if new
    const auto [at, added] = slot.try_emplace(key, bits.size() / words);
    if (added) bits.resize(bits.size() + words, 0);
    return &bits[*at * words];
  };
  for (int n = 0; n < nodes_; ++n) {
    auto& out = t.by_node[static_cast<std::size_t>(n)];
    out.reserve(needs[static_cast<std::size_t>(n)].size());
    for (contract::TileId id : needs[static_cast<std::size_t>(n)]) {
      contract::TileDelivery d{id, contract::TileSource::host, contract::NodeId()};
      if (holds(contract::NodeId(n), id)) {
        d.source = contract::TileSource::cache;
      } else {
        std::uint64_t* h = received_by(id.key());
        // Nearest upstream holder: the ring runs n-1 -> n, so the fewest hops come from the
        // holder with the smallest (n - holder) mod nodes.
        for (int hops = 1; hops < nodes_; ++hops)
          if (const int k = (n - hops + nodes_) % nodes_;
              ((h[k / 64] >> (k % 64)) & 1) || holds(contract::NodeId(k), id)) {
            d.source = contract::TileSource::peer;
            d.from = contract::NodeId(k);
            break;
          }
        h[n / 64] |= std::uint64_t{1} << (n % 64);
      }
      out.push_back(d);
    }
  }
  contract::SourceCounts counts;
  for (const auto& out : t.by_node) counts.add(out);
  t.host_tiles = counts.host;
  t.peer_tiles = counts.peer;
  t.cache_hits = counts.cache;

  for (int n = 0; n < nodes_; ++n) {
    NodeCache& c = caches_[static_cast<std::size_t>(n)];
    if (policy_ == CachePolicy::drop_unused) c.clear();
    for (contract::TileId id : needs[static_cast<std::size_t>(n)]) c[id.key()] = ++uses_;
    if (c.size() > capacity_) {                                     // the least recently used go
      std::vector<std::pair<std::uint64_t, std::uint64_t>> by_use;  // (last use, key)
      by_use.reserve(c.size());
      c.for_each([&](std::uint64_t key, std::uint64_t used) { by_use.emplace_back(used, key); });
      const auto cut = by_use.begin() + static_cast<std::ptrdiff_t>(by_use.size() - capacity_);
      std::nth_element(by_use.begin(), cut, by_use.end());
      for (auto it = by_use.begin(); it != cut; ++it) c.erase(it->second);
    }
  }
  return t;
}

}  // namespace we::host
