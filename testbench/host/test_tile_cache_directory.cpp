// Where each tile a node needs comes from, frame after frame.
#include <catch2/catch.hpp>
#include <map>

#include "host/tile_cache_directory.hpp"

using namespace we::host;
using namespace we::contract;

namespace {
TileId tile(std::uint16_t x) { return TileId{0, x, 0, 0}; }
}  // namespace

TEST_CASE("directory: first use comes from the host, reuse from the cache", "[host][directory]") {
  TileCacheDirectory d(2, CachePolicy::drop_unused, 16384);
  auto t = d.resolve_frame({{tile(1), tile(2)}, {tile(3)}});
  CHECK(t.host_tiles == 3);
  CHECK(t.peer_tiles == 0);
  t = d.resolve_frame({{tile(1), tile(2)}, {tile(3)}});
  CHECK(t.cache_hits == 3);
  CHECK(t.host_tiles == 0);
}

TEST_CASE("directory: a tile two nodes need crosses AGP once, then the ring", "[host][directory]") {
  TileCacheDirectory d(3, CachePolicy::drop_unused, 16384);
  auto t = d.resolve_frame({{tile(1)}, {tile(1)}, {}});
  CHECK(t.host_tiles == 1);
  CHECK(t.peer_tiles == 1);
  CHECK(t.by_node[1][0].source == TileSource::peer);
  CHECK(t.by_node[1][0].from == NodeId(0));
  // Next frame node 2 needs it: both 0 and 1 hold it; 1 is one hop upstream of 2.
  t = d.resolve_frame({{}, {}, {tile(1)}});
  CHECK(t.by_node[2][0].source == TileSource::peer);
  CHECK(t.by_node[2][0].from == NodeId(1));
}

TEST_CASE("directory: drop_unused forgets a tile not used in a frame, lru keeps it within capacity",
          "[host][directory]") {
  TileCacheDirectory drop(1, CachePolicy::drop_unused, 16384);
  drop.resolve_frame({{tile(1), tile(2)}});
  drop.resolve_frame({{tile(2)}});
  CHECK_FALSE(drop.holds(NodeId(0), tile(1)));
  CHECK(drop.resolve_frame({{tile(1)}}).host_tiles == 1);

  TileCacheDirectory lru(1, CachePolicy::lru, 2);
  lru.resolve_frame({{tile(1), tile(2)}});
  lru.resolve_frame({{tile(2)}});
  CHECK(lru.holds(NodeId(0), tile(1)));  // kept across a frame that did not use it
  lru.resolve_frame({{tile(3)}});        // capacity 2: the least recently used (1) goes
  CHECK_FALSE(lru.holds(NodeId(0), tile(1)));
  CHECK(lru.holds(NodeId(0), tile(2)));
  CHECK(lru.resident(NodeId(0)) == 2);
  CHECK_THROWS(parse_cache_policy("fifo"));
}

TEST_CASE("directory: the tile key map agrees with std::map through inserts, erases and clears", "[host][directory]") {
  TileKeyMap m;
  std::map<std::uint64_t, std::uint64_t> ref;
  std::uint64_t x = 12345;
  auto next = [&] {  // xorshift: keys from a small range so that inserts, finds and erases collide
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return x;
  };
  for (int step = 0; step < 200000; ++step) {
    const std::uint64_t key = next() % 5000, op = next() % 10;
    if (op < 5) {
      const auto [v, added] = m.try_emplace(key, std::uint64_t(step));
      const auto [it, ref_added] = ref.try_emplace(key, std::uint64_t(step));
      REQUIRE(added == ref_added);
      REQUIRE(*v == it->second);
    } else if (op < 8) {
      m.erase(key);
      ref.erase(key);
    } else {
      const std::uint64_t* v = m.find(key);
      const auto it = ref.find(key);
      REQUIRE((v != nullptr) == (it != ref.end()));
      if (v) REQUIRE(*v == it->second);
    }
    REQUIRE(m.size() == ref.size());
    if (step % 50000 == 49999) {
      std::map<std::uint64_t, std::uint64_t> seen;
      m.for_each([&](std::uint64_t k, std::uint64_t v) { seen[k] = v; });
      REQUIRE(seen == ref);
      m.clear();
      ref.clear();
    }
  }
}
