// Forward rasterization: warping a tile's footprint and setting up its quads.
#include "model/ibrw/raster.hpp"

#include <algorithm>

namespace we::ibrw {

TileRasterizer::TileRasterizer(const KernelParams& params) : params_(params) {
  recip_[0] = 0;
  log2_[0] = 0;
  for (int n = 1; n < 256; ++n) {
    recip_[n] = 1.0f / float(n);
    log2_[n] = static_cast<float>(std::log2(double(n)));
  }
}

template <bool kSetUp>
TileWarpCounts TileRasterizer::warp_tile(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                         const std::uint8_t* mask) {
  TileWarpCounts counts;
  const int stride = tile.size + 1;
  if (stride > stride_ || corners_.empty()) {
    stride_ = stride;
    const std::size_t n = std::size_t(stride) * stride;
    d_.resize(n);
    corners_.resize(n);
    far_.resize(n);
    // At most two records a sample, rounded up to whole vectors of the widest SIMD target.
    cap_ = (2 * n + 15) / 16 * 16;
    ints_.assign(std::size_t(kIntFields) * cap_, 0);
    floats_.assign(std::size_t(kFloatFields) * cap_, 0.f);
    queued_corner_.assign(4 * cap_, 0);
    queued_scale_.assign(std::size_t(kQueuedScales) * cap_, 0.f);
    queued_first_row_.assign(cap_, 0);
  }
  const int width = ref.width(), height = ref.height();
  nrec_ = 0;
  const int ni = std::max(0, std::min(tile.size, width - tile.i0));
  const int nj = std::max(0, std::min(tile.size, height - tile.j0));
  fw_ = std::max(0, std::min(tile.size + 1, width - tile.i0));
  fh_ = std::max(0, std::min(tile.size + 1, height - tile.j0));
  if (ni == 0 || nj == 0) return counts;

  for (int b = 0; b < fh_; ++b)
    for (int a = 0; a < fw_; ++a) d_[std::size_t(b) * stride_ + a] = disparity_of(ref.z(tile.i0 + a, tile.j0 + b));
  warp_grid_each(w, tile.i0 + 0.5, tile.j0 + 0.5, fw_, fh_, d_.data(), stride_, params_.hither,
                 [&](int a, int b, const WarpedPoint& p) {
                   const std::size_t k = std::size_t(b) * stride_ + a;
                   Corner& c = corners_[k];
                   c.valid = p.valid;
                   if (!p.valid) return;
                   c.x = p.x;
                   c.y = p.y;
                   c.inv_z = static_cast<float>(p.inv_z);
                   if (!kSetUp) return;
                   // Corners so far out that no screen is near are never drawn (and would not fit the
                   // fixed point): x or y below -kFar or above kFar.
                   constexpr double kFar = double(1 << 24);
                   far_[k] = std::max(std::fabs(p.x), std::fabs(p.y)) > kFar;
                   // 8-bit colour as the tile's 8-byte samples keep it; +1/2 so that >> 13 rounds.
                   const glm::vec3 rgb =
                       glm::clamp(ref.color.at(tile.i0 + a, tile.j0 + b), glm::vec3(0.f), glm::vec3(1.f));
                   auto fix = [](float v) { return std::int64_t((v * 255.0f + 0.5f) * 8192.0f + 0.5f) - 1; };  // v >= 0
                   c.channel[0] = std::int32_t(fix(rgb.r));
                   c.channel[1] = std::int32_t(fix(rgb.g));
                   c.channel[2] = std::int32_t(fix(rgb.b));
                 });

  const bool splat = params_.reconstruction == Reconstruction::splat;
  // Factors are bytes and the setup's fixed point assumes short edges: at most 255 locations.
  const double max_edge = std::min(params_.max_edge_locations, 255.0), t = params_.max_disparity_step;
  auto length = [](const Corner& p, const Corner& q) { return std::max(std::fabs(p.x - q.x), std::fabs(p.y - q.y)); };
  // An edge of exactly k locations (the identity warp at 2x2: k = 2) must give k, not k + 1, when
  // rounding leaves it a hair longer.
  // (An integer ceil: std::ceil is a slow emulation on baseline x86-64; len is in [0, 255] here or
  // the edge is not connected.)
  auto factor = [](double len) {
    const double v = std::min(len - 1e-6, 255.0);
    const int i = static_cast<int>(v);
    return std::clamp(i + int(v > double(i)), 1, 255);
  };
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      if (mask && !mask[b * tile.size + a]) continue;
      const std::size_t k = std::size_t(b) * stride_ + a;
      const Corner& c00 = corners_[k];
      if (!c00.valid) continue;
      ++counts.samples;
      if (splat) {
        counts.subsamples += 1;
        if (kSetUp) queue_record(k, k, k, k, 1, 1, 0);
        continue;
      }
      const bool has_right = a + 1 < fw_, has_down = b + 1 < fh_;
      const double d00 = d_[k];
      double top = 0, left = 0;
      bool right = false, down = false;
      if (has_right && corners_[k + 1].valid && disparities_connect(d00, d_[k + 1], t)) {
        top = length(c00, corners_[k + 1]);
        right = top <= max_edge;
      }
      if (has_down && corners_[k + stride_].valid && disparities_connect(d00, d_[k + stride_], t)) {
        left = length(c00, corners_[k + stride_]);
        down = left <= max_edge;
      }
      if (right && down && corners_[k + stride_ + 1].valid &&
          disparities_connect(d00, d_[k + 1], d_[k + stride_], d_[k + stride_ + 1], t)) {
        const Corner& c11 = corners_[k + stride_ + 1];
        const double bottom = length(corners_[k + stride_], c11), rightside = length(corners_[k + 1], c11);
        if (bottom <= max_edge && rightside <= max_edge) {
          const int nu = factor(std::max(top, bottom)), nv = factor(std::max(left, rightside));
          counts.subsamples += nu * nv;
          if (kSetUp) queue_record(k, k + 1, k + stride_, k + stride_ + 1, nu, nv, 0);
          continue;
        }
      }
      // Unconnected quad: the top edge (or the sample alone), then the left edge below the sample.
      const int nu = right ? factor(top) : 1, nv = down ? factor(left) : 1;
      counts.subsamples += nu + nv - 1;
      if (!kSetUp) continue;
      const std::size_t k10 = right ? k + 1 : k;
      queue_record(k, k10, k, k10, nu, 1, 0);
      if (down) queue_record(k, k, k + stride_, k + stride_, 1, nv, 1);
    }
  if (kSetUp) set_up_records();
  return counts;
}

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask) {
  return warp_tile<true>(ref, tile, w, mask);
}

TileWarpCounts TileRasterizer::count(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                     const std::uint8_t* mask) {
  return warp_tile<false>(ref, tile, w, mask);
}

TileWarpCounts TileRasterizer::landed_regions(const TileWarpCounts& counts, const DepthImage& ref,
                                              const TileCoord& tile, const std::uint8_t* mask,
                                              const RegionGridSpec& grid, std::vector<std::uint32_t>& regions) const {
  regions.clear();
  const int ni = std::max(0, std::min(tile.size, ref.width() - tile.i0));
  const int nj = std::max(0, std::min(tile.size, ref.height() - tile.j0));
  const int columns = grid.columns();
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      if (mask && !mask[b * tile.size + a]) continue;
      const Corner& c = corners_[std::size_t(b) * stride_ + a];
      if (!c.valid || !(c.x >= 0 && c.x < grid.width && c.y >= 0 && c.y < grid.height)) continue;
      const auto r = std::uint32_t(int(c.y) / grid.region_height * columns + int(c.x) / grid.region_width);
      if (regions.empty() || regions.back() != r) regions.push_back(r);  // neighbours mostly share one
    }
  std::sort(regions.begin(), regions.end());
  regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
  return counts;
}

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask, const RegionGridSpec& grid,
                                    std::vector<std::uint32_t>& regions) {
  return landed_regions(warp(ref, tile, w, mask), ref, tile, mask, grid, regions);
}

TileWarpCounts TileRasterizer::count(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                     const std::uint8_t* mask, const RegionGridSpec& grid,
                                     std::vector<std::uint32_t>& regions) {
  return landed_regions(count(ref, tile, w, mask), ref, tile, mask, grid, regions);
}

void TileRasterizer::rasterize_reference(Warpbuffer& wb) const { rasterize<Warpbuffer>(wb); }

void TileRasterizer::queue_record(std::size_t k00, std::size_t k10, std::size_t k01, std::size_t k11, int nu, int nv,
                                  int first_row) {
  if (far_[k00] | far_[k10] | far_[k01] | far_[k11]) return;
  const std::size_t k = nrec_++;
  queued_corner_[0 * cap_ + k] = std::int32_t(k00);
  queued_corner_[1 * cap_ + k] = std::int32_t(k10);
  queued_corner_[2 * cap_ + k] = std::int32_t(k01);
  queued_corner_[3 * cap_ + k] = std::int32_t(k11);
  // The z-test key's scale: 1/z pushed back by the quad's magnification (params.hpp, density_bias).
  queued_scale_[kBias * cap_ + k] = 1.0f - float(params_.density_bias) * (log2_[nu] + log2_[nv]);
  queued_scale_[kIu * cap_ + k] = recip_[nu];
  queued_scale_[kIv * cap_ + k] = recip_[nv];
  queued_first_row_[k] = first_row;
  ints_[kNu * cap_ + k] = nu;
  ints_[kNv * cap_ + k] = nv - first_row;
}

// The scalar reference of the quad setup (raster_simd.cpp's SetUpRecords does it a record a lane).
void TileRasterizer::set_up_records_reference() {
  const std::size_t n = nrec_, cap = cap_;
  const std::int32_t* __restrict corner = queued_corner_.data();
  const float* __restrict scale = queued_scale_.data();
  const std::int32_t* __restrict first_row = queued_first_row_.data();
  std::int32_t* __restrict ints = ints_.data();
  float* __restrict floats = floats_.data();
  constexpr double kFar = double(1 << 24);
  // floor for values known to lie in [-bias, bias): truncating a positive value is floor (into
  // 32 bits: v + bias < 2^31 here), and std::floor is a slow emulation on baseline x86-64.
  auto ifloor = [](double v, double bias) { return std::int32_t(v + bias) - std::int32_t(bias); };
  for (std::size_t k = 0; k < n; ++k) {
    const Corner &c00 = corners_[std::size_t(corner[0 * cap + k])], &c10 = corners_[std::size_t(corner[1 * cap + k])];
    const Corner &c01 = corners_[std::size_t(corner[2 * cap + k])], &c11 = corners_[std::size_t(corner[3 * cap + k])];
    const double x00 = c00.x, y00 = c00.y, x10 = c10.x, y10 = c10.y, x01 = c01.x, y01 = c01.y, x11 = c11.x, y11 = c11.y;
    const double x_lo = std::min(std::min(x00, x10), std::min(x01, x11));
    const double x_hi = std::max(std::max(x00, x10), std::max(x01, x11));
    const double y_lo = std::min(std::min(y00, y10), std::min(y01, y11));
    const double y_hi = std::max(std::max(y00, y10), std::max(y01, y11));
    const std::int32_t ox = ifloor(x00, 2 * kFar), oy = ifloor(y00, 2 * kFar);
    ints[kOx * cap + k] = ox;
    ints[kOy * cap + k] = oy;
    floats[kXlo * cap + k] = float(x_lo - ox);
    floats[kXhi * cap + k] = float(x_hi - ox);
    floats[kYlo * cap + k] = float(y_lo - oy);
    floats[kYhi * cap + k] = float(y_hi - oy);
    // Integer channels x, y, r, g, b of the corners; positions in 16.16 relative to (ox, oy).
    // Corners are within 2 max_edge_locations (< 512) of c00: 2^26 in 16.16 is 1024 locations.
    auto fixed = [&](double v, std::int32_t o) { return ifloor((v - o) * 65536.0 + 0.5, double(1 << 26)) + (1 << 11); };
    const std::int32_t p00[5] = {fixed(x00, ox), fixed(y00, oy), c00.channel[0], c00.channel[1], c00.channel[2]};
    const std::int32_t p10[5] = {fixed(x10, ox), fixed(y10, oy), c10.channel[0], c10.channel[1], c10.channel[2]};
    const std::int32_t p01[5] = {fixed(x01, ox), fixed(y01, oy), c01.channel[0], c01.channel[1], c01.channel[2]};
    const std::int32_t p11[5] = {fixed(x11, ox), fixed(y11, oy), c11.channel[0], c11.channel[1], c11.channel[2]};
    const float bias = scale[kBias * cap + k], iu = scale[kIu * cap + k], iv = scale[kIv * cap + k], iuv = iu * iv;
    const float z00 = c00.inv_z * bias, z10 = c10.inv_z * bias, z01 = c01.inv_z * bias, z11 = c11.inv_z * bias;
    // Forward differences of bilinear interpolation: dl = (p01 - p00) / n_v, step = (p10 - p00) / n_u,
    // dstep = (p11 - p01 - (p10 - p00)) / (n_u n_v), each integer channel scaled in float and
    // truncated (the differences stay far inside 32 bits), z in float. The left edge below an
    // unconnected quad's sample starts one row down.
    const bool down = first_row[k] != 0;
    for (int ch = 0; ch < 5; ++ch) {
      const std::int32_t top = p10[ch] - p00[ch];
      const std::int32_t dl = std::int32_t(float(p01[ch] - p00[ch]) * iv), step = std::int32_t(float(top) * iu);
      const std::int32_t dstep = std::int32_t(float((p11[ch] - p01[ch]) - top) * iuv);
      ints[std::size_t(kStart + ch) * cap + k] = down ? p00[ch] + dl : p00[ch];
      ints[std::size_t(kDl + ch) * cap + k] = dl;
      ints[std::size_t(kStep + ch) * cap + k] = down ? step + dstep : step;
      ints[std::size_t(kDstep + ch) * cap + k] = dstep;
    }
    const float dl_z = (z01 - z00) * iv, step_z = (z10 - z00) * iu, dstep_z = ((z11 - z01) - (z10 - z00)) * iuv;
    floats[kStartZ * cap + k] = down ? z00 + dl_z : z00;
    floats[kDlZ * cap + k] = dl_z;
    floats[kStepZ * cap + k] = down ? step_z + dstep_z : step_z;
    floats[kDstepZ * cap + k] = dstep_z;
  }
}

}  // namespace we::ibrw
