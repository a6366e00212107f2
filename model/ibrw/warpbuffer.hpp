// One region's warpbuffer (the region accumulator's store) and the layout of regions on the screen.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "model/ibrw/box.hpp"
#include "model/ibrw/params.hpp"

namespace we::ibrw {

// A subsample as the warpbuffer keeps it: 4 bytes of desired 1/z for the z-test and 4 bytes of
// payload, 8 bytes as in the paper: 8-bit R, G, B and the sub-location offset, 4 bits each axis
// (1/16 location; the offset is rounded to the nearest 16th, so a subsample sits at location + q/16).
struct SubsamplePayload {
  // 8-bit r, g, b (in [0, 256): the rasterizer's channels >> 13) and offsets in 16ths, in [0, 16).
  static std::uint32_t pack(int r, int g, int b, int qx, int qy) {
    return std::uint32_t(r) | std::uint32_t(g) << 8 | std::uint32_t(b) << 16 | std::uint32_t(qx) << 24 |
           std::uint32_t(qy) << 28;
  }
  static glm::vec3 color(std::uint32_t p) {
    return glm::vec3(float(p & 255u), float((p >> 8) & 255u), float((p >> 16) & 255u)) * (1.0f / 255.0f);
  }
  static float offset_x(std::uint32_t p) { return float((p >> 24) & 15u) * (1.0f / 16.0f); }
  static float offset_y(std::uint32_t p) { return float(p >> 28) * (1.0f / 16.0f); }
};

// The warpbuffer of one region: width x height locations whose top-left is global location (x0, y0)
// (the region's own locations plus the guard band). Desired 1/z is the z-test key: larger is
// nearer, sky is 0 and an empty location is kEmpty, so any subsample beats empty and any surface
// beats sky; equal keys keep the smaller payload. Each location thus keeps the maximum of its
// subsamples under one total order, and the warpbuffer does not depend on the order in which tiles
// (or their subsamples) arrive: the engine may take its bins in any order and match the golden model. Reset reuses the
// storage: no allocation once it has grown to a region's size.
class Warpbuffer {
 public:
  static constexpr float kEmpty = -1.0f;

  void reset(int x0, int y0, int width, int height);

  int x0() const { return x0_; }
  int y0() const { return y0_; }
  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t index(int lx, int ly) const { return std::size_t(ly) * std::size_t(width_) + std::size_t(lx); }
  bool empty_at(int lx, int ly) const { return inv_z_[index(lx, ly)] == kEmpty; }
  float inv_z(int lx, int ly) const { return inv_z_[index(lx, ly)]; }
  std::uint32_t payload(int lx, int ly) const { return payload_[index(lx, ly)]; }
  // Subsamples that reached a location of this warpbuffer (z-test passed or not), since reset.
  std::int64_t arrivals() const { return arrivals_; }

  // The rasterizer's sink interface: n subsamples from `p`, stepping by `d` (fixed point, see
  // raster.hpp); `checked` when some may fall outside.
  template <bool checked, class Channels>
  void span(Channels p, const Channels& d, int n);

  // The stores themselves, for the SIMD rasterizer (raster_simd.cpp), which does the same z-test.
  float* inv_z_data() { return inv_z_.data(); }
  std::uint32_t* payload_data() { return payload_.data(); }
  void add_arrivals(std::int64_t n) { arrivals_ += n; }

 private:
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  std::vector<float> inv_z_;
  std::vector<std::uint32_t> payload_;
  std::int64_t arrivals_ = 0;
};

// Regions on the desired image: region (rx, ry) owns pixels [rx W, (rx + 1) W) x [ry H, (ry + 1) H),
// clipped to the image (the last column and row may be partial).
struct RegionLayout {
  int image_width = 0, image_height = 0;        // pixels
  int region_width = 128, region_height = 128;  // pixels
  int supersampling = 2;
  int guard = 0;  // locations, KernelParams::guard()

  static RegionLayout of(int image_width, int image_height, const KernelParams& p, int region_width = 128,
                         int region_height = 128) {
    return {image_width, image_height, region_width, region_height, p.supersampling, p.guard()};
  }
  int columns() const { return (image_width + region_width - 1) / region_width; }
  int rows() const { return (image_height + region_height - 1) / region_height; }
  int width_locations() const { return image_width * supersampling; }
  int height_locations() const { return image_height * supersampling; }
  // The region's own locations (a tile is binned to the region iff its box meets them).
  WarpbufferBox core(int rx, int ry) const;
  // Resets `wb` to the region's own locations grown by the guard band.
  void prepare(Warpbuffer& wb, int rx, int ry) const;
};

template <bool checked, class Channels>
void Warpbuffer::span(Channels p, const Channels& d, int n) {
  float* const z = inv_z_.data();
  std::uint32_t* const pay = payload_.data();
  const unsigned w = unsigned(width_), h = unsigned(height_);
  std::int64_t arrived = 0;
  for (int k = 0; k < n; ++k, p += d) {
    const int lx = p.x >> 16, ly = p.y >> 16;
    if constexpr (checked)
      if (unsigned(lx) >= w || unsigned(ly) >= h) continue;
    const std::size_t i = std::size_t(ly) * w + unsigned(lx);
    ++arrived;
    if (p.z >= z[i]) {
      // The three 8.13 colour fields to 8 bits each, and the offsets' 16ths.
      const std::uint32_t packed = SubsamplePayload::pack((p.r >> 13) & 0xFF, (p.g >> 13) & 0xFF, (p.b >> 13) & 0xFF,
                                                          (p.x >> 12) & 15, (p.y >> 12) & 15);
      // Equal depths go to the smaller payload: the result is then the same in any arrival order.
      if (p.z > z[i] || packed < pay[i]) {
        z[i] = p.z;
        pay[i] = packed;
      }
    }
  }
  arrivals_ += arrived;
}

}  // namespace we::ibrw
