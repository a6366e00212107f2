// Tile records in memory and in the scene cache.
//
// File (native little-endian, x86-64): "WETILES1", u32 version, u32 tile size, width, height,
// segments (0 or 1), max segments, u64 content hash, f64 max disparity step, u32 tiles; then for
// each known tile in ascending order: u32 tile index, u8 primitives, and each primitive's i32
// samples, six f64 (u0, v0, u1, v1, d_min, d_max) and, with segments, its mask as
// ceil(size^2 / 8) bytes of bits (row-major, least significant first); last, the u64 ContentHash of
// everything before it.
#include "host/tile_records.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>

#include "model/config/input_file.hpp"
#include "scenes/atomic_file.hpp"
#include "scenes/scene.hpp"

namespace we::host {
namespace {

constexpr char kMagic[8] = {'W', 'E', 'T', 'I', 'L', 'E', 'S', '1'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kMaskChunk = std::size_t{1} << 16;  // bytes of masks a chunk

void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
template <class T>
void put(std::string& out, T v) {
  put(out, &v, sizeof v);
}

// Reads values off a file's bytes; any read past the end makes it not ok().
struct Cursor {
  const std::string& bytes;
  std::size_t at = 0;
  bool failed = false;
  template <class T>
  T get() {
    T v{};
    if (at + sizeof v > bytes.size()) {
      failed = true;
      return v;
    }
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  const unsigned char* take(std::size_t n) {
    if (at + n > bytes.size()) {
      failed = true;
      return nullptr;
    }
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + at;
    at += n;
    return p;
  }
};

void put_header(std::string& out, const TileRecordsKey& key, std::uint32_t tiles) {
  put(out, kMagic, sizeof kMagic);
  put(out, kVersion);
  put(out, static_cast<std::uint32_t>(key.tile_size));
  put(out, static_cast<std::uint32_t>(key.width));
  put(out, static_cast<std::uint32_t>(key.height));
  put(out, static_cast<std::uint32_t>(key.segments));
  put(out, static_cast<std::uint32_t>(key.segments ? key.max_segments : 1));
  put(out, key.content);
  put(out, key.max_disparity_step);
  put(out, tiles);
}

std::uint64_t checksum(const char* data, std::size_t bytes) {
  scenes::ContentHash h;
  h.update(data, bytes);
  return h.digest();
}

}  // namespace

TileRecords::TileRecords(int tiles_x, int tiles_y, int tile_size)
    : tiles_x_(tiles_x),
      tiles_y_(tiles_y),
      tile_size_(tile_size),
      first_(static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y), -1),
      count_(first_.size(), 0) {}

std::uint8_t* TileRecords::new_mask() {
  const std::size_t n = static_cast<std::size_t>(tile_size_) * tile_size_;
  if (mask_chunks_.empty() || chunk_used_ + n > std::max(kMaskChunk, n)) {
    mask_chunks_.push_back(std::make_unique<std::uint8_t[]>(std::max(kMaskChunk, n)));
    chunk_used_ = 0;
  }
  std::uint8_t* m = mask_chunks_.back().get() + chunk_used_;
  chunk_used_ += n;
  return m;
}

void TileRecords::set_whole(std::size_t tile, int samples, const ibrw::TileFrustum& frustum) {
  first_[tile] = static_cast<std::int32_t>(prims_.size());
  count_[tile] = 1;
  prims_.push_back({0, samples, frustum, nullptr});
  changed_ = true;
}

void TileRecords::set_segments(std::size_t tile, const std::vector<ibrw::TileSegment>& segments) {
  first_[tile] = static_cast<std::int32_t>(prims_.size());
  count_[tile] = static_cast<std::uint8_t>(segments.size());
  std::uint8_t seg = 0;
  for (const ibrw::TileSegment& s : segments) {
    std::uint8_t* m = new_mask();
    std::copy(s.mask.begin(), s.mask.end(), m);
    prims_.push_back({seg++, s.samples, s.frustum, m});
  }
  changed_ = true;
}

std::filesystem::path TileRecords::file_for(const TileRecordsKey& key) {
  std::string params;
  put_header(params, key, 0);
  return scenes::scene_cache_dir() / "tiles" /
         fmt::format("{:016x}-{:016x}.tiles", key.content, checksum(params.data(), params.size()));
}

namespace {

// A records file's bytes when its header is `key`'s (all but the tile count) and its checksum (of
// everything before it, in its last 8 bytes) holds; else nothing. `records` is where they begin.
std::optional<std::string> checked_bytes(const std::filesystem::path& file, const TileRecordsKey& key,
                                         std::size_t& records) {
  if (!config::regular_file_problem(file.string()).empty()) return {};  // missing, or a FIFO that would block
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in) return {};
    bytes.resize(static_cast<std::size_t>(std::max<std::streamoff>(0, in.tellg())));
    in.seekg(0);
    if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) return {};
  }
  std::string expected;
  put_header(expected, key, 0);
  records = expected.size() - sizeof(std::uint32_t);
  if (bytes.size() < expected.size() + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), expected.data(), records) != 0)
    return {};
  std::uint64_t sum;
  std::memcpy(&sum, bytes.data() + bytes.size() - sizeof sum, sizeof sum);
  if (sum != checksum(bytes.data(), bytes.size() - sizeof sum)) return {};
  return bytes;
}

// A segment's mask from its bits (ts x ts, row-major, least significant first): false when a
// member lies outside the tile's ni x nj samples in the image or the members are not `samples`.
bool unpack_mask(const unsigned char* bits, int ts, int ni, int nj, int samples, std::vector<std::uint8_t>& mask) {
  mask.assign(static_cast<std::size_t>(ts) * ts, 0);
  int members = 0;
  for (int b = 0; b < ts; ++b)
    for (int a = 0; a < ts; ++a) {
      const std::size_t q = static_cast<std::size_t>(b) * ts + a;
      const std::uint8_t bit = (bits[q / 8] >> (q % 8)) & 1;
      if (bit && (a >= ni || b >= nj)) return false;
      mask[q] = bit;
      members += bit;
    }
  return members == samples;
}

}  // namespace

bool TileRecords::load(const std::filesystem::path& file, const TileRecordsKey& key) {
  std::size_t records = 0;
  const std::optional<std::string> read = checked_bytes(file, key, records);
  if (!read) return false;
  const std::string& bytes = *read;
  const std::size_t sum_bytes = sizeof(std::uint64_t);
  const int ts = tile_size_;
  const std::size_t mask_bytes = (static_cast<std::size_t>(ts) * ts + 7) / 8;
  const std::size_t max_count = key.segments ? static_cast<std::size_t>(std::max(1, key.max_segments)) : 1;
  Cursor c{bytes, records};
  const std::uint32_t tiles = c.get<std::uint32_t>();
  if (tiles > first_.size()) return false;
  // Parsed into fresh records first, so a damaged file leaves this one as it was.
  TileRecords got(tiles_x_, tiles_y_, ts);
  got.prims_.reserve(tiles);  // one a tile at least
  std::int64_t previous = -1;
  std::vector<ibrw::TileSegment> segs;
  for (std::uint32_t r = 0; r < tiles; ++r) {
    const std::uint32_t k = c.get<std::uint32_t>();
    const std::size_t n = c.get<std::uint8_t>();
    if (c.failed || k >= first_.size() || static_cast<std::int64_t>(k) <= previous || n < 1 || n > max_count)
      return false;
    previous = k;
    const int i0 = static_cast<int>(k % static_cast<std::uint32_t>(tiles_x_)) * ts;
    const int j0 = static_cast<int>(k / static_cast<std::uint32_t>(tiles_x_)) * ts;
    const int ni = std::min(ts, key.width - i0), nj = std::min(ts, key.height - j0);
    int total = 0;
    segs.assign(key.segments ? n : 0, {});
    ibrw::TileFrustum whole;
    for (std::size_t p = 0; p < n; ++p) {
      const int samples = c.get<std::int32_t>();
      ibrw::TileFrustum f;
      f.u0 = c.get<double>(), f.v0 = c.get<double>(), f.u1 = c.get<double>(), f.v1 = c.get<double>();
      f.d_min = c.get<double>(), f.d_max = c.get<double>();
      if (c.failed || samples < 0 || samples > ni * nj) return false;
      total += samples;
      if (!key.segments) {
        whole = f;
        continue;
      }
      const unsigned char* bits = c.take(mask_bytes);
      ibrw::TileSegment& s = segs[p];
      s.samples = samples;
      s.frustum = f;
      if (!bits || !unpack_mask(bits, ts, ni, nj, samples, s.mask)) return false;
    }
    if (total != ni * nj) return false;  // the primitives are the tile's samples, each once
    if (key.segments)
      got.set_segments(k, segs);
    else
      got.set_whole(k, total, whole);
  }
  if (c.failed || c.at != bytes.size() - sum_bytes) return false;
  adopt(std::move(got));
  return true;
}

void TileRecords::adopt(TileRecords&& got) {
  prims_.reserve(prims_.size() + got.prims_.size());
  for (std::size_t k = 0; k < first_.size(); ++k) {
    if (!got.known(k) || known(k)) continue;
    first_[k] = static_cast<std::int32_t>(prims_.size());
    count_[k] = got.count_[k];
    prims_.insert(prims_.end(), got.begin(k), got.end(k));
  }
  // The masks move with their chunks (pointers into them stay good), ahead of the chunk being
  // filled; with none being filled, the next mask starts a chunk of its own.
  if (mask_chunks_.empty()) chunk_used_ = std::max(kMaskChunk, static_cast<std::size_t>(tile_size_) * tile_size_);
  for (auto& chunk : got.mask_chunks_) mask_chunks_.insert(mask_chunks_.begin(), std::move(chunk));
}

void TileRecords::save(const std::filesystem::path& file, const TileRecordsKey& key) const {
  std::string out;
  std::uint32_t tiles = 0;
  for (std::size_t k = 0; k < first_.size(); ++k) tiles += known(k);
  put_header(out, key, tiles);
  const int ts = tile_size_;
  const std::size_t mask_bytes = (static_cast<std::size_t>(ts) * ts + 7) / 8;
  std::vector<unsigned char> bits(mask_bytes);
  for (std::size_t k = 0; k < first_.size(); ++k) {
    if (!known(k)) continue;
    put(out, static_cast<std::uint32_t>(k));
    put(out, count_[k]);
    for (const SegmentRecord* p = begin(k); p != end(k); ++p) {
      put(out, static_cast<std::int32_t>(p->samples));
      for (double v : {p->frustum.u0, p->frustum.v0, p->frustum.u1, p->frustum.v1, p->frustum.d_min, p->frustum.d_max})
        put(out, v);
      if (!key.segments) continue;
      std::fill(bits.begin(), bits.end(), 0);
      for (std::size_t q = 0; q < static_cast<std::size_t>(ts) * ts; ++q)
        if (p->mask[q]) bits[q / 8] |= static_cast<unsigned char>(1u << (q % 8));
      put(out, bits.data(), bits.size());
    }
  }
  put(out, checksum(out.data(), out.size()));
  scenes::write_file_atomically(file, out);
}

}  // namespace we::host
