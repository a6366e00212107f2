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

// The warpbuffer layouts of a frame's region jobs: whole regions, and the half-size regions whose
// quarters a split region's quadrant jobs are (host.allocation split).
struct FrameLayouts {
  FrameLayouts() = default;
  FrameLayouts(const config::Config& cfg, const ibrw::Camera& camera, const ibrw::KernelParams& kp);
  struct Place {
    const ibrw::RegionLayout& layout;
    int rx, ry;
  };
  // The layout and region coordinates a job renders into.
  Place place(const RegionJob& job) const;

  ibrw::RegionLayout whole, quadrants;
};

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
  FrameLayouts layouts_;
  std::vector<PerNode> nodes_;
  ibrw::Image image_;
  std::vector<std::uint8_t> holes_;
  std::int64_t hole_pixels_ = 0;
};

}  // namespace we::host
