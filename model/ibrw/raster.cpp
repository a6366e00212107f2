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

template <TileRasterizer::Stage kStage>
TileWarpCounts TileRasterizer::warp_tile(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                         const std::uint8_t* mask) {
  const int stride = tile.size + 1;
  if (stride > stride_ || fp_.d.empty()) {
    stride_ = stride;
    const std::size_t n = std::size_t(stride) * stride;
    // Whole vectors of the widest SIMD target (16 lanes) past the last row and its neighbours.
    const std::size_t padded = n + std::size_t(stride) + 2 * 16;
    for (auto* v : {&fp_.d, &fp_.x, &fp_.y}) v->assign(padded, 0.0);
    fp_.inv_z.assign(padded, 0.f);
    for (auto* v : {&fp_.channel[0], &fp_.channel[1], &fp_.channel[2]}) v->assign(padded, 0);
    fp_.valid.assign(padded, 0);
    fp_.far.assign(padded, 0);
    scratch_.assign(3 * (std::size_t(stride) + 16), 0.0);
    own_.assign(std::size_t(stride) + 16, 0);
    // At most two records a sample, and a whole vector of the widest target beyond, rounded up to
    // whole vectors.
    cap_ = (2 * n + 16 + 15) / 16 * 16;
    ints_.assign(std::size_t(soa::kIntFields) * cap_, 0);
    floats_.assign(std::size_t(soa::kFloatFields) * cap_, 0.f);
    queued_.assign(std::size_t(soa::kQueuedFields) * cap_, 0);
  }
  const int width = ref.width(), height = ref.height();
  nrec_ = 0;
  const int ni = std::max(0, std::min(tile.size, width - tile.i0));
  const int nj = std::max(0, std::min(tile.size, height - tile.j0));
  fw_ = footprint_extent(tile.size, width, tile.i0);
  fh_ = footprint_extent(tile.size, height, tile.j0);
  if (ni == 0 || nj == 0) return {};
  const TileWarpCounts counts = warp_target_ == kReferenceWarp
                                    ? warp_tile_reference<kStage>(ref, tile, w, mask, ni, nj)
                                    : simd_warp_footprint(ref, tile, w, mask, ni, nj, kStage);
  if (kStage == Stage::set_up) {
    // Whole vectors past the last queued record index the footprint's first corner.
    for (std::size_t k = nrec_; k < nrec_ + 16; ++k) {
      queued_[soa::kQ00 * cap_ + k] = 0;
      queued_[soa::kQCode * cap_ + k] = 0;
      queued_[soa::kQNu * cap_ + k] = 1;
      queued_[soa::kQNv * cap_ + k] = 1;
    }
    if (warp_target_ == kReferenceWarp)
      set_up_records_reference();
    else
      set_up_records();
  }
  return counts;
}

bool TileRasterizer::footprint_in_front() const {
  for (int b = 0; b < fh_; ++b)
    for (int a = 0; a < fw_; ++a) {
      const std::size_t k = std::size_t(b) * stride_ + a;
      if (!fp_.valid[k] || !(fp_.inv_z[k] > 0)) return false;
    }
  return true;
}

bool TileRasterizer::footprint_edges_within_reference(double limit) const {
  // One comparison an edge, or-ed: no chain of maxima to wait on.
  int longer = 0;
  for (int b = 0; b < fh_; ++b) {
    const double *x = &fp_.x[std::size_t(b) * stride_], *y = &fp_.y[std::size_t(b) * stride_];
    for (int a = 0; a + 1 < fw_; ++a)
      longer |= int(std::abs(x[a + 1] - x[a]) > limit) | int(std::abs(y[a + 1] - y[a]) > limit);
    if (b + 1 == fh_) break;
    for (int a = 0; a < fw_; ++a)
      longer |= int(std::abs(x[a + stride_] - x[a]) > limit) | int(std::abs(y[a + stride_] - y[a]) > limit);
  }
  return longer == 0;
}

float TileRasterizer::least_inv_z_reference(int a0, int b0, int a1, int b1) const {
  float least = fp_.inv_z[std::size_t(b0) * stride_ + a0];
  for (int b = b0; b <= b1; ++b) {
    const float* inv_z = &fp_.inv_z[std::size_t(b) * stride_];
    for (int a = a0; a <= a1; ++a) least = inv_z[a] < least ? inv_z[a] : least;
  }
  return least;
}

// The scalar reference of raster_simd-inl.h's WarpTile, step for step in one body so that the two
// read side by side (the tests compare them bit for bit).
template <TileRasterizer::Stage kStage>
TileWarpCounts TileRasterizer::warp_tile_reference(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                                   const std::uint8_t* mask, int ni, int nj) {
  TileWarpCounts counts;
  for (int b = 0; b < fh_; ++b)
    for (int a = 0; a < fw_; ++a) fp_.d[std::size_t(b) * stride_ + a] = disparity_of(ref.z(tile.i0 + a, tile.j0 + b));
  warp_grid_each(w, tile.i0 + 0.5, tile.j0 + 0.5, fw_, fh_, fp_.d.data(), stride_, params_.hither,
                 [&](int a, int b, const WarpedPoint& p) {
                   const std::size_t k = std::size_t(b) * stride_ + a;
                   fp_.valid[k] = -std::int64_t(p.valid);
                   if (!p.valid) return;
                   fp_.x[k] = p.x;
                   fp_.y[k] = p.y;
                   fp_.inv_z[k] = static_cast<float>(p.inv_z);
                   if (kStage != Stage::set_up) return;
                   // Corners so far out that no screen is near are never drawn (and would not fit the
                   // fixed point): x or y below -kFar or above kFar.
                   constexpr double kFar = double(1 << 24);
                   fp_.far[k] = -std::int64_t(std::max(std::fabs(p.x), std::fabs(p.y)) > kFar);
                   // 8-bit colour as the tile's 8-byte samples keep it; +1/2 so that >> 13 rounds.
                   const glm::vec3 rgb =
                       glm::clamp(ref.color.at(tile.i0 + a, tile.j0 + b), glm::vec3(0.f), glm::vec3(1.f));
                   auto fix = [](float v) { return std::int64_t((v * 255.0f + 0.5f) * 8192.0f + 0.5f) - 1; };  // v >= 0
                   fp_.channel[0][k] = std::int32_t(fix(rgb.r));
                   fp_.channel[1][k] = std::int32_t(fix(rgb.g));
                   fp_.channel[2][k] = std::int32_t(fix(rgb.b));
                 });
  if (kStage == Stage::footprint) return counts;

  const bool splat = params_.reconstruction == Reconstruction::splat;
  // Factors are bytes and the setup's fixed point assumes short edges: at most 255 locations.
  const double max_edge = std::min(params_.max_edge_locations, 255.0), t = params_.max_disparity_step;
  const double *x = fp_.x.data(), *y = fp_.y.data(), *d = fp_.d.data();
  const std::int64_t* valid = fp_.valid.data();
  auto length = [&](std::size_t p, std::size_t q) { return std::max(std::fabs(x[p] - x[q]), std::fabs(y[p] - y[q])); };
  // An edge of exactly k locations (the identity warp at 2x2: k = 2) must give k, not k + 1, when
  // rounding leaves it a hair longer.
  // (An integer ceil: std::ceil is a slow emulation on baseline x86-64; len is in [0, 255] here or
  // the edge is not connected.)
  auto factor = [](double len) {
    const double v = std::min(len - 1e-6, 255.0);
    const int i = static_cast<int>(v);
    return std::clamp(i + int(v > double(i)), 1, 255);
  };
  const std::size_t s = std::size_t(stride_);
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      if (mask && !mask[b * tile.size + a]) continue;
      const std::size_t k = std::size_t(b) * s + a;
      if (!valid[k]) continue;
      ++counts.samples;
      if (splat) {
        counts.subsamples += 1;
        if (kStage == Stage::set_up) queue_record(k, 0, 1, 1);
        continue;
      }
      const bool has_right = a + 1 < fw_, has_down = b + 1 < fh_;
      const double d00 = d[k];
      double top = 0, left = 0;
      bool right = false, down = false;
      if (has_right && valid[k + 1] && disparities_connect(d00, d[k + 1], t)) {
        top = length(k, k + 1);
        right = top <= max_edge;
      }
      if (has_down && valid[k + s] && disparities_connect(d00, d[k + s], t)) {
        left = length(k, k + s);
        down = left <= max_edge;
      }
      if (right && down && valid[k + s + 1] && disparities_connect(d00, d[k + 1], d[k + s], d[k + s + 1], t)) {
        const double bottom = length(k + s, k + s + 1), rightside = length(k + 1, k + s + 1);
        if (bottom <= max_edge && rightside <= max_edge) {
          const int nu = factor(std::max(top, bottom)), nv = factor(std::max(left, rightside));
          counts.subsamples += nu * nv;
          if (kStage == Stage::set_up) queue_record(k, soa::kRight | soa::kDown, nu, nv);
          continue;
        }
      }
      // Unconnected quad: the top edge (or the sample alone), then the left edge below the sample.
      const int nu = right ? factor(top) : 1, nv = down ? factor(left) : 1;
      counts.subsamples += nu + nv - 1;
      if (kStage != Stage::set_up) continue;
      queue_record(k, right ? soa::kRight : 0, nu, 1);
      if (down) queue_record(k, soa::kDown | soa::kFirstRow, 1, nv);
    }
  return counts;
}

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask) {
  return warp_tile<Stage::set_up>(ref, tile, w, mask);
}

TileWarpCounts TileRasterizer::count(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                     const std::uint8_t* mask) {
  return warp_tile<Stage::counts>(ref, tile, w, mask);
}

void TileRasterizer::footprint(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w) {
  warp_tile<Stage::footprint>(ref, tile, w, nullptr);
}

TileWarpCounts TileRasterizer::landed_regions(const TileWarpCounts& counts, const DepthImage& ref,
                                              const TileCoord& tile, const std::uint8_t* mask, const RegionLayout& grid,
                                              std::vector<std::uint32_t>& regions) {
  regions.clear();
  const int ni = std::max(0, std::min(tile.size, ref.width() - tile.i0));
  const int nj = std::max(0, std::min(tile.size, ref.height() - tile.j0));
  LandedRegionCollector c{grid, regions};
  if (warp_target_ != kReferenceWarp) {
    simd_landed_regions(ni, nj, mask, tile.size, c);
  } else {
    for (int b = 0; b < nj; ++b)
      for (int a = 0; a < ni; ++a) {
        const std::size_t k = std::size_t(b) * stride_ + a;
        if ((!mask || mask[b * tile.size + a]) && fp_.valid[k]) c.add(fp_.x[k], fp_.y[k]);
      }
  }
  std::sort(regions.begin(), regions.end());
  regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
  return counts;
}

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask, const RegionLayout& grid,
                                    std::vector<std::uint32_t>& regions) {
  return landed_regions(warp(ref, tile, w, mask), ref, tile, mask, grid, regions);
}

TileWarpCounts TileRasterizer::count(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                     const std::uint8_t* mask, const RegionLayout& grid,
                                     std::vector<std::uint32_t>& regions) {
  return landed_regions(count(ref, tile, w, mask), ref, tile, mask, grid, regions);
}

bool TileRasterizer::lands_in(const DepthImage& ref, const TileCoord& tile, const std::uint8_t* mask, int x0, int y0,
                              int x1, int y1) const {
  const int ni = std::max(0, std::min(tile.size, ref.width() - tile.i0));
  const int nj = std::max(0, std::min(tile.size, ref.height() - tile.j0));
  // x >= x0 is int(x) >= x0 for x0 >= 0, as LandedRegionCollector places a sample.
  for (int b = 0; b < nj; ++b)
    for (int a = 0; a < ni; ++a) {
      const std::size_t k = std::size_t(b) * stride_ + a;
      if ((!mask || mask[b * tile.size + a]) && fp_.valid[k] && fp_.x[k] >= x0 && fp_.x[k] < x1 && fp_.y[k] >= y0 &&
          fp_.y[k] < y1)
        return true;
    }
  return false;
}

void TileRasterizer::rasterize_reference(Warpbuffer& wb) const { rasterize<Warpbuffer>(wb); }

void TileRasterizer::queue_record(std::size_t k00, int code, int nu, int nv) {
  const std::size_t k10 = k00 + std::size_t(code & soa::kRight),
                    k01 = code & soa::kDown ? k00 + std::size_t(stride_) : k00;
  if (fp_.far[k00] | fp_.far[k10] | fp_.far[k01] | fp_.far[k10 + k01 - k00]) return;
  const std::size_t k = nrec_++;
  queued_[soa::kQ00 * cap_ + k] = std::int32_t(k00);
  queued_[soa::kQCode * cap_ + k] = code;
  queued_[soa::kQNu * cap_ + k] = nu;
  queued_[soa::kQNv * cap_ + k] = nv;
}

// The scalar reference of the quad setup (raster_simd.cpp's SetUpRecords does it a record a lane).
void TileRasterizer::set_up_records_reference() {
  const std::size_t n = nrec_, cap = cap_;
  const std::int32_t* __restrict queued = queued_.data();
  const double* __restrict cx = fp_.x.data(), * __restrict cy = fp_.y.data();
  const float* __restrict cz = fp_.inv_z.data();
  std::int32_t* __restrict ints = ints_.data();
  float* __restrict floats = floats_.data();
  constexpr double kFar = double(1 << 24);
  // floor for values known to lie in [-bias, bias): truncating a positive value is floor (into
  // 32 bits: v + bias < 2^31 here), and std::floor is a slow emulation on baseline x86-64.
  auto ifloor = [](double v, double bias) { return std::int32_t(v + bias) - std::int32_t(bias); };
  for (std::size_t k = 0; k < n; ++k) {
    const int code = queued[soa::kQCode * cap + k], nu = queued[soa::kQNu * cap + k], nv = queued[soa::kQNv * cap + k];
    const std::size_t k00 = std::size_t(queued[soa::kQ00 * cap + k]), k10 = k00 + std::size_t(code & soa::kRight);
    const std::size_t k01 = code & soa::kDown ? k00 + std::size_t(stride_) : k00, k11 = k10 + k01 - k00;
    const double x00 = cx[k00], y00 = cy[k00], x10 = cx[k10], y10 = cy[k10], x01 = cx[k01], y01 = cy[k01],
                 x11 = cx[k11], y11 = cy[k11];
    const double x_lo = std::min(std::min(x00, x10), std::min(x01, x11));
    const double x_hi = std::max(std::max(x00, x10), std::max(x01, x11));
    const double y_lo = std::min(std::min(y00, y10), std::min(y01, y11));
    const double y_hi = std::max(std::max(y00, y10), std::max(y01, y11));
    const std::int32_t ox = ifloor(x00, 2 * kFar), oy = ifloor(y00, 2 * kFar);
    ints[soa::kOx * cap + k] = ox;
    ints[soa::kOy * cap + k] = oy;
    floats[soa::kXlo * cap + k] = float(x_lo - ox);
    floats[soa::kXhi * cap + k] = float(x_hi - ox);
    floats[soa::kYlo * cap + k] = float(y_lo - oy);
    floats[soa::kYhi * cap + k] = float(y_hi - oy);
    // Integer channels x, y, r, g, b of the corners; positions in 16.16 relative to (ox, oy).
    // Corners are within 2 max_edge_locations (< 512) of c00: 2^26 in 16.16 is 1024 locations.
    auto fixed = [&](double v, std::int32_t o) { return ifloor((v - o) * 65536.0 + 0.5, double(1 << 26)) + (1 << 11); };
    const std::int32_t *r = fp_.channel[0].data(), *g = fp_.channel[1].data(), *bl = fp_.channel[2].data();
    const std::int32_t p00[5] = {fixed(x00, ox), fixed(y00, oy), r[k00], g[k00], bl[k00]};
    const std::int32_t p10[5] = {fixed(x10, ox), fixed(y10, oy), r[k10], g[k10], bl[k10]};
    const std::int32_t p01[5] = {fixed(x01, ox), fixed(y01, oy), r[k01], g[k01], bl[k01]};
    const std::int32_t p11[5] = {fixed(x11, ox), fixed(y11, oy), r[k11], g[k11], bl[k11]};
    // The z-test key's scale: 1/z pushed back by the quad's magnification (params.hpp, density_bias).
    const float bias = 1.0f - float(params_.density_bias) * (log2_[nu] + log2_[nv]);
    const float iu = recip_[nu], iv = recip_[nv], iuv = iu * iv;
    const float z00 = cz[k00] * bias, z10 = cz[k10] * bias, z01 = cz[k01] * bias, z11 = cz[k11] * bias;
    // Forward differences of bilinear interpolation: dl = (p01 - p00) / n_v, step = (p10 - p00) / n_u,
    // dstep = (p11 - p01 - (p10 - p00)) / (n_u n_v), each integer channel scaled in float and
    // truncated (the differences stay far inside 32 bits), z in float. The left edge below an
    // unconnected quad's sample starts one row down.
    const bool down = (code & soa::kFirstRow) != 0;
    ints[soa::kNu * cap + k] = nu;
    ints[soa::kNv * cap + k] = nv - down;
    for (int ch = 0; ch < 5; ++ch) {
      const std::int32_t top = p10[ch] - p00[ch];
      const std::int32_t dl = std::int32_t(float(p01[ch] - p00[ch]) * iv), step = std::int32_t(float(top) * iu);
      const std::int32_t dstep = std::int32_t(float((p11[ch] - p01[ch]) - top) * iuv);
      ints[std::size_t(soa::kStart + ch) * cap + k] = down ? p00[ch] + dl : p00[ch];
      ints[std::size_t(soa::kDl + ch) * cap + k] = dl;
      ints[std::size_t(soa::kStep + ch) * cap + k] = down ? step + dstep : step;
      ints[std::size_t(soa::kDstep + ch) * cap + k] = dstep;
    }
    const float dl_z = (z01 - z00) * iv, step_z = (z10 - z00) * iu, dstep_z = ((z11 - z01) - (z10 - z00)) * iuv;
    floats[soa::kStartZ * cap + k] = down ? z00 + dl_z : z00;
    floats[soa::kDlZ * cap + k] = dl_z;
    floats[soa::kStepZ * cap + k] = down ? step_z + dstep_z : step_z;
    floats[soa::kDstepZ * cap + k] = dstep_z;
  }
}

}  // namespace we::ibrw
