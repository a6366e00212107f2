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

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask) {
  TileWarpCounts counts;
  const int stride = tile.size + 1;
  if (stride > stride_ || corners_.empty()) {
    stride_ = stride;
    const std::size_t n = std::size_t(stride) * stride;
    d_.resize(n);
    warped_.resize(n);
    corners_.resize(n);
    // At most two records a sample, rounded up to whole vectors of the widest SIMD target.
    cap_ = (2 * n + 15) / 16 * 16;
    ints_.assign(std::size_t(kIntFields) * cap_, 0);
    floats_.assign(std::size_t(kFloatFields) * cap_, 0.f);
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
  warp_grid(w, tile.i0 + 0.5, tile.j0 + 0.5, fw_, fh_, d_.data(), stride_, params_.hither, warped_.data());
  for (int b = 0; b < fh_; ++b)
    for (int a = 0; a < fw_; ++a) {
      const std::size_t k = std::size_t(b) * stride_ + a;
      const WarpedPoint& p = warped_[k];
      Corner& c = corners_[k];
      c.valid = p.valid;
      if (!p.valid) continue;
      c.x = p.x;
      c.y = p.y;
      c.inv_z = static_cast<float>(p.inv_z);
      // 8-bit colour as the tile's 8-byte samples keep it; +1/2 so that >> 13 rounds.
      const glm::vec3 rgb = glm::clamp(ref.color.at(tile.i0 + a, tile.j0 + b), glm::vec3(0.f), glm::vec3(1.f));
      auto fix = [](float v) { return std::int64_t((v * 255.0f + 0.5f) * 8192.0f + 0.5f) - 1; };  // v >= 0
      c.channel[0] = std::int32_t(fix(rgb.r));
      c.channel[1] = std::int32_t(fix(rgb.g));
      c.channel[2] = std::int32_t(fix(rgb.b));
    }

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
        add_record(c00, c00, c00, c00, 1, 1, 0);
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
          add_record(c00, corners_[k + 1], corners_[k + stride_], c11, nu, nv, 0);
          continue;
        }
      }
      // Unconnected quad: the top edge (or the sample alone), then the left edge below the sample.
      const int nu = right ? factor(top) : 1, nv = down ? factor(left) : 1;
      counts.subsamples += nu + nv - 1;
      add_record(c00, right ? corners_[k + 1] : c00, c00, right ? corners_[k + 1] : c00, nu, 1, 0);
      if (down) add_record(c00, c00, corners_[k + stride_], corners_[k + stride_], 1, nv, 1);
    }
  return counts;
}

TileWarpCounts TileRasterizer::warp(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                    const std::uint8_t* mask, const RegionGridSpec& grid,
                                    std::vector<std::uint32_t>& regions) {
  const TileWarpCounts counts = warp(ref, tile, w, mask);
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

void TileRasterizer::rasterize_reference(Warpbuffer& wb) const { rasterize<Warpbuffer>(wb); }

void TileRasterizer::add_record(const Corner& c00, const Corner& c10, const Corner& c01, const Corner& c11, int nu,
                                int nv, int first_row) {
  // Corners so far out that no screen is near are never drawn (and would not fit the fixed point).
  constexpr double kFar = double(1 << 24);
  const double x_lo = std::min(std::min(c00.x, c10.x), std::min(c01.x, c11.x));
  const double x_hi = std::max(std::max(c00.x, c10.x), std::max(c01.x, c11.x));
  const double y_lo = std::min(std::min(c00.y, c10.y), std::min(c01.y, c11.y));
  const double y_hi = std::max(std::max(c00.y, c10.y), std::max(c01.y, c11.y));
  if (x_lo < -kFar || y_lo < -kFar || x_hi > kFar || y_hi > kFar) return;
  // floor for values known to lie above -bias: truncating a positive value is floor, and
  // std::floor is a slow emulation on baseline x86-64.
  auto ifloor = [](double v, double bias) { return std::int32_t(std::int64_t(v + bias) - std::int64_t(bias)); };
  const std::size_t k = nrec_++;
  const std::int32_t ox = ifloor(c00.x, 2 * kFar), oy = ifloor(c00.y, 2 * kFar);
  ints_[kOx * cap_ + k] = ox;
  ints_[kOy * cap_ + k] = oy;
  floats_[kXlo * cap_ + k] = float(x_lo - ox);
  floats_[kXhi * cap_ + k] = float(x_hi - ox);
  floats_[kYlo * cap_ + k] = float(y_lo - oy);
  floats_[kYhi * cap_ + k] = float(y_hi - oy);
  // Corners are within 2 max_edge_locations (< 512) of c00: 2^26 in 16.16 is 1024 locations.
  auto fixed = [&](double v) { return ifloor(v * 65536.0 + 0.5, double(1 << 26)) + (1 << 11); };
  auto channels = [&](const Corner& c) {
    SubsampleChannels s;
    s.x = fixed(c.x - ox);
    s.y = fixed(c.y - oy);
    s.r = c.channel[0];
    s.g = c.channel[1];
    s.b = c.channel[2];
    s.z = c.inv_z;
    return s;
  };
  SubsampleChannels p00 = channels(c00), p10 = channels(c10), p01 = channels(c01), p11 = channels(c11);
  // The z-test key: 1/z pushed back by the quad's magnification (params.hpp, density_bias).
  const float bias = 1.0f - float(params_.density_bias) * (log2_[nu] + log2_[nv]);
  p00.z *= bias;
  p10.z *= bias;
  p01.z *= bias;
  p11.z *= bias;
  const float iu = recip_[nu], iv = recip_[nv], iuv = iu * iv;
  auto scale = [](std::int64_t v, float f) { return std::int32_t(float(v) * f); };
  // a - b (- (c - d)), each integer channel scaled by f; z likewise in float.
  auto diff = [&](const SubsampleChannels& a, const SubsampleChannels& b, const SubsampleChannels* c,
                  const SubsampleChannels* d, float f) {
    auto one = [&](std::int32_t SubsampleChannels::*m) {
      return scale(std::int64_t(a.*m - b.*m) - (c ? std::int64_t(c->*m - d->*m) : 0), f);
    };
    SubsampleChannels o;
    o.x = one(&SubsampleChannels::x);
    o.y = one(&SubsampleChannels::y);
    o.r = one(&SubsampleChannels::r);
    o.g = one(&SubsampleChannels::g);
    o.b = one(&SubsampleChannels::b);
    o.z = (c ? (a.z - b.z) - (c->z - d->z) : a.z - b.z) * f;
    return o;
  };
  const SubsampleChannels dl = diff(p01, p00, nullptr, nullptr, iv), step0 = diff(p10, p00, nullptr, nullptr, iu);
  const SubsampleChannels dstep = diff(p11, p01, &p10, &p00, iuv);
  SubsampleChannels start = p00, step = step0;
  for (int l = 0; l < first_row; ++l) {
    start += dl;
    step += dstep;
  }
  ints_[kNu * cap_ + k] = nu;
  ints_[kNv * cap_ + k] = nv - first_row;
  set_channels(kStart, kStartZ, k, start);
  set_channels(kDl, kDlZ, k, dl);
  set_channels(kStep, kStepZ, k, step);
  set_channels(kDstep, kDstepZ, k, dstep);
}

}  // namespace we::ibrw
