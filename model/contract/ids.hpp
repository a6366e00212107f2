// Strong index types of the host-to-engine contract, so a node is never passed for a region.
#pragma once

#include <cstdint>
#include <functional>

namespace we::contract {

template <typename Tag, typename T = std::int32_t>
struct Id {
  T value{};
  constexpr Id() = default;
  constexpr explicit Id(T v) : value(v) {}
  friend constexpr bool operator==(Id a, Id b) { return a.value == b.value; }
  friend constexpr bool operator!=(Id a, Id b) { return a.value != b.value; }
  friend constexpr bool operator<(Id a, Id b) { return a.value < b.value; }
};

using NodeId = Id<struct NodeTag>;
using RegionId = Id<struct RegionTag>;

// A tile (or one depth segment of it) of a reference image: the unit the host selects, bins and
// sends, and the unit a tile cache holds.
struct TileId {
  std::uint32_t image = 0;   // reference image index in the scene
  std::uint16_t tile_x = 0;  // tile column and row in that image
  std::uint16_t tile_y = 0;
  std::uint8_t segment = 0;  // depth segment (0 for a whole tile)

  constexpr std::uint64_t key() const {
    return (std::uint64_t{image} << 40) | (std::uint64_t{tile_x} << 24) | (std::uint64_t{tile_y} << 8) | segment;
  }
  friend constexpr bool operator==(TileId a, TileId b) { return a.key() == b.key(); }
  friend constexpr bool operator!=(TileId a, TileId b) { return a.key() != b.key(); }
  friend constexpr bool operator<(TileId a, TileId b) { return a.key() < b.key(); }
};

}  // namespace we::contract

template <>
struct std::hash<we::contract::TileId> {
  std::size_t operator()(we::contract::TileId t) const noexcept { return std::hash<std::uint64_t>{}(t.key()); }
};
