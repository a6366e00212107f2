// Each tile's primitives as the host derives them from a reference image's depths: the whole tile,
// or its segments (vfcts, oc), each with its samples, frustum and sample mask. They are kept across
// runs in the scene cache, one file an image and set of parameters, so a later run that needs no
// pixels (detail `predicted` with vfc or vfcts) reads none: only this file and the EXR's header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "model/ibrw/segment.hpp"
#include "model/ibrw/tile.hpp"

namespace we::host {

// Everything a tile's primitives depend on: the image's bytes and the kernels' parameters the
// segmentation and frusta use.
struct TileRecordsKey {
  std::uint64_t content = 0;  // scenes::file_content_hash of the image's file
  int width = 0, height = 0;
  int tile_size = 16;
  bool segments = false;  // segments (segment_tile) or whole tiles (tile_frustum)
  int max_segments = 8;   // with segments only
  double max_disparity_step = 0.1;
};

class TileRecords {
 public:
  struct SegmentRecord {
    std::uint8_t segment = 0;
    int samples = 0;
    ibrw::TileFrustum frustum;
    const std::uint8_t* mask = nullptr;  // tile_size x tile_size, row-major; null for a whole tile
  };

  TileRecords() = default;
  TileRecords(int tiles_x, int tiles_y, int tile_size);

  bool known(std::size_t tile) const { return first_[tile] >= 0; }
  std::size_t count(std::size_t tile) const { return count_[tile]; }
  // Tile `tile`'s primitives (needs known(tile)). Masks stay where they are while the records live.
  const SegmentRecord* begin(std::size_t tile) const { return prims_.data() + first_[tile]; }
  const SegmentRecord* end(std::size_t tile) const { return begin(tile) + count_[tile]; }

  // A whole tile, or its segments (masks copied), made from the pixels.
  void set_whole(std::size_t tile, int samples, const ibrw::TileFrustum& frustum);
  void set_segments(std::size_t tile, const std::vector<ibrw::TileSegment>& segments);
  // Tiles set since construction or load: the file is behind.
  bool changed() const { return changed_; }

  // The file for `key`: scene_cache_dir()/tiles/<content>-<parameters>.tiles (hashes in hex).
  static std::filesystem::path file_for(const TileRecordsKey& key);
  // Takes the file's tiles. false (nothing taken) when it is missing, or damaged (truncated, a
  // checksum that does not match, a record out of range), or made for another key: the caller
  // then derives the tiles from the pixels and saves over it.
  bool load(const std::filesystem::path& file, const TileRecordsKey& key);
  // Every known tile, written atomically. Throws SceneError when the file cannot be written.
  void save(const std::filesystem::path& file, const TileRecordsKey& key) const;

 private:
  std::uint8_t* new_mask();
  // The tiles of `got` (read from a file) that these records do not know yet, with their masks.
  void adopt(TileRecords&& got);

  int tiles_x_ = 0, tiles_y_ = 0, tile_size_ = 16;
  std::vector<std::int32_t> first_;  // per tile: its first primitive in prims_, -1 not known
  std::vector<std::uint8_t> count_;  // per tile: its primitives
  std::vector<SegmentRecord> prims_;
  // Masks in fixed chunks, never moved: frames hold pointers to them.
  std::vector<std::unique_ptr<std::uint8_t[]>> mask_chunks_;
  std::size_t chunk_used_ = 0;
  bool changed_ = false;
};

}  // namespace we::host
