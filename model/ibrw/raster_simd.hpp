// The arguments of the warp array's SIMD kernels (raster_simd-inl.h), which every Highway target's
// copy takes alike: raw pointers into TileRasterizer's structure of arrays (raster_soa.hpp) and the
// warpbuffer, so the kernels need none of the class's privates.
#pragma once

#include <cstddef>
#include <cstdint>

namespace we::ibrw::simd {
// The warpbuffer's stores and extent, as every target's kernel takes them.
struct Target {
  float* z;
  std::uint32_t* payload;
  std::int32_t x0, y0, width, height;
};
// The queued records the quad setup reads (c00, code, n_u, n_v: raster.hpp's queue_record), the
// footprint's corners they index, the tables of 1 / n and log2 n, and the record fields it writes.
struct SetUpArrays {
  const std::int32_t *q00, *qcode, *qnu, *qnv;
  std::int32_t stride;
  const double *x, *y;
  const float* inv_z;
  const std::int32_t* channel[3];
  const float *recip, *log2;
  float density_bias;
  std::int32_t* ints;
  float* floats;
};
// One tile's warp (raster.cpp's warp_tile_reference does the same a sample at a time): the
// reference image's depth and colour from the footprint's first sample (row stride image_width),
// the footprint's extent and the owned samples', the incremental warp's start and steps, the
// decision's thresholds; the footprint and the queue it writes, scratch; what it counted.
struct WarpArrays {
  const float *z, *rgb;
  std::ptrdiff_t image_width;
  int fw, fh, ni, nj, stride;
  const std::uint8_t* mask;
  int mask_stride;
  double row[3], du[3], dv[3], b[3];
  double hither, max_edge, max_step;
  bool splat, set_up;
  bool footprint_only;  // the footprint alone: no decision, no counts
  double *d, *x, *y;
  float* inv_z;
  std::int32_t* channel[3];
  std::int64_t *valid, *far;  // 0 or -1
  double* ax;                 // 3 (stride + 16)
  std::int64_t* own;          // stride + 16
  std::int32_t *q00, *qcode, *qnu, *qnv;
  std::int64_t samples, subsamples;
  std::size_t nrec;
};
// The footprint and owned samples landed_regions reads, and the SIMD decision's row scratch.
struct LandedArrays {
  const double *x, *y;
  const std::int64_t* valid;
  const std::uint8_t* mask;
  int mask_stride, ni, nj, stride;
  std::int64_t* own;  // stride + 16
};
// Compress-store by a permutation: row m lists the lanes of mask m's set bits in order (the rest
// lane 0), for masks of up to 8 lanes (the widest target's doubles). One look-up a mask, then one
// permutation a field, where Highway's CompressStore works the mask out again for every field.
struct CompressTable {
  std::int32_t lanes[256][8];
};
constexpr CompressTable make_compress_table() {
  CompressTable t{};
  for (int m = 0; m < 256; ++m) {
    int n = 0;
    for (int l = 0; l < 8; ++l)
      if ((m >> l) & 1) t.lanes[m][n++] = l;
  }
  return t;
}
inline constexpr CompressTable kCompress = make_compress_table();
}  // namespace we::ibrw::simd
