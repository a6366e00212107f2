// Forward rasterization: warping a tile's footprint and setting up its quads.
#include "model/ibrw/raster.hpp"

#include <algorithm>

namespace we::ibrw {

TileRasterizer::TileRasterizer(const KernelParams& params) : params_(params) {
  recip_[0] = 0;
  for (int n = 1; n < 256; ++n) recip_[n] = 1.0f / float(n);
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
    quads_.resize(n);
  }
  const int width = ref.width(), height = ref.height();
  ni_ = std::max(0, std::min(tile.size, width - tile.i0));
  nj_ = std::max(0, std::min(tile.size, height - tile.j0));
  fw_ = std::max(0, std::min(tile.size + 1, width - tile.i0));
  fh_ = std::max(0, std::min(tile.size + 1, height - tile.j0));
  if (ni_ == 0 || nj_ == 0) {
    ni_ = nj_ = 0;
    return counts;
  }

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
      // 8-bit colour as the tile's 8-byte samples keep it; +1/2 so that >> 16 rounds.
      const glm::vec3 rgb = glm::clamp(ref.color.at(tile.i0 + a, tile.j0 + b), glm::vec3(0.f), glm::vec3(1.f));
      auto fix = [](float v) { return static_cast<std::int32_t>(std::lround((v * 255.0f + 0.5f) * 65536.0f)) - 1; };
      c.r = fix(rgb.r);
      c.g = fix(rgb.g);
      c.b = fix(rgb.b);
    }

  const bool splat = params_.reconstruction == Reconstruction::splat;
  const double max_edge = params_.max_edge_locations, t = params_.max_disparity_step;
  auto length = [](const Corner& p, const Corner& q) { return std::max(std::fabs(p.x - q.x), std::fabs(p.y - q.y)); };
  // An edge of exactly k locations (the identity warp at 2x2: k = 2) must give k, not k + 1, when
  // rounding leaves it a hair longer.
  auto factor = [](double len) { return std::clamp(static_cast<int>(std::ceil(len - 1e-6)), 1, 255); };
  for (int b = 0; b < nj_; ++b)
    for (int a = 0; a < ni_; ++a) {
      Quad& q = quads_[std::size_t(b) * stride_ + a];
      q = Quad{};
      if (mask && !mask[b * tile.size + a]) continue;
      const std::size_t k = std::size_t(b) * stride_ + a;
      const Corner& c00 = corners_[k];
      if (!c00.valid) continue;
      ++counts.samples;
      q.flags = kSample;
      if (splat) {
        counts.subsamples += 1;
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
          q.flags = kQuad;
          q.nu = static_cast<std::uint8_t>(factor(std::max(top, bottom)));
          q.nv = static_cast<std::uint8_t>(factor(std::max(left, rightside)));
          counts.subsamples += q.nu * q.nv;
          continue;
        }
      }
      if (right) {
        q.flags |= kRight;
        q.nu = static_cast<std::uint8_t>(factor(top));
      }
      if (down) {
        q.flags |= kDown;
        q.nv = static_cast<std::uint8_t>(factor(left));
      }
      counts.subsamples += (right ? q.nu : 1) + (down ? q.nv - 1 : 0);
    }
  return counts;
}

}  // namespace we::ibrw
