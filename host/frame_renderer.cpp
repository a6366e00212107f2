// Rendering one region of the frame with the kernels.
#include "host/frame_renderer.hpp"

namespace we::host {

FrameLayouts::FrameLayouts(const config::Config& cfg, const ibrw::Camera& camera, const ibrw::KernelParams& kp) {
  const int w = static_cast<int>(cfg.integer("region.width")), h = static_cast<int>(cfg.integer("region.height"));
  whole = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w, h);
  quadrants = ibrw::RegionLayout::of(camera.width(), camera.height(), kp, w / 2, h / 2);
}

FrameLayouts::Place FrameLayouts::place(const RegionJob& job) const {
  const int rx = job.region.value % whole.columns(), ry = job.region.value / whole.columns(), q = job.quadrant;
  if (q < 0) return {whole, rx, ry};
  return {quadrants, 2 * rx + q % 2, 2 * ry + q / 2};
}

FrameRenderer::FrameRenderer(const config::Config& cfg, const HostFrame& frame)
    : frame_(frame), kp_(kernel_params(cfg)), layouts_(cfg, frame.camera, kp_),
      image_(frame.camera.width(), frame.camera.height()),
      holes_(static_cast<std::size_t>(frame.camera.width()) * frame.camera.height(), 0) {
  for (std::size_t n = 0; n < frame.job.nodes.size(); ++n)
    nodes_.push_back(PerNode{ibrw::TileRasterizer(kp_), ibrw::Warpbuffer(), ibrw::RegionReconstructor(kp_)});
}

void FrameRenderer::render(int node, const RegionJob& region) {
  PerNode& n = nodes_[static_cast<std::size_t>(node)];
  const FrameLayouts::Place at = layouts_.place(region);
  at.layout.prepare(n.wb, at.rx, at.ry);
  for (const TileJob& t : region.tiles) {
    const Primitive& p = frame_.primitives[t.primitive];
    n.raster.warp(*frame_.images.at(p.image), p.tile, frame_.transforms.at(p.image), p.mask);
    n.raster.rasterize(n.wb);
  }
  hole_pixels_ += n.recon.reconstruct(n.wb, at.layout, at.rx, at.ry, image_, &holes_).hole_pixels;
}

}  // namespace we::host
