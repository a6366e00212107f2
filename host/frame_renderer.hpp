// The image detail's functional work: a node's region rendered with the kernels, tile by tile in
// its bin's order, into the frame's image. One rasterizer, warpbuffer and reconstructor a node,
// so the image is the same whichever node renders a region and in whatever order regions finish.
#pragma once

#include <cstdint>
#include <vector>

#include "host/host_model.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/warp.hpp"
#include "model/ibrw/warpbuffer.hpp"

namespace we::host {

class FrameRenderer final : public RegionRenderer {
 public:
  FrameRenderer(const config::Config& cfg, const HostFrame& frame);
  void render(int node, const RegionJob& region) override;

  const ibrw::Image& image() const { return image_; }
  const std::vector<std::uint8_t>& holes() const { return holes_; }
  std::int64_t hole_pixels() const { return hole_pixels_; }

 private:
  struct PerNode {
    ibrw::TileRasterizer raster;
    ibrw::Warpbuffer wb;
    ibrw::RegionReconstructor recon;
  };
  const HostFrame& frame_;
  ibrw::KernelParams kp_;
  ibrw::RegionLayout layout_;
  ibrw::RegionLayout quadrants_;  // half-size regions: a split region's quarters
  std::map<std::uint32_t, ibrw::WarpTransform> transforms_;
  std::vector<PerNode> nodes_;
  ibrw::Image image_;
  std::vector<std::uint8_t> holes_;
  std::int64_t hole_pixels_ = 0;
};

}  // namespace we::host
