// Rendering one region of the frame with the kernels.
#include "host/frame_renderer.hpp"

namespace we::host {

FrameRenderer::FrameRenderer(const config::Config& cfg, const HostFrame& frame)
    : frame_(frame), kp_(kernel_params(cfg)),
      layout_(ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp_,
                                     static_cast<int>(cfg.integer("region.width")),
                                     static_cast<int>(cfg.integer("region.height")))),
      quadrants_(ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp_,
                                        static_cast<int>(cfg.integer("region.width")) / 2,
                                        static_cast<int>(cfg.integer("region.height")) / 2)),
      image_(frame.camera.width(), frame.camera.height()),
      holes_(static_cast<std::size_t>(frame.camera.width()) * frame.camera.height(), 0) {
  for (const auto& [index, img] : frame.images)
    transforms_.emplace(index, ibrw::WarpTransform::between(img->camera, frame.camera, kp_.supersampling));
  for (std::size_t n = 0; n < frame.job.nodes.size(); ++n)
    nodes_.push_back(PerNode{ibrw::TileRasterizer(kp_), ibrw::Warpbuffer(), ibrw::RegionReconstructor(kp_)});
}

void FrameRenderer::render(int node, const RegionJob& region) {
  PerNode& n = nodes_[static_cast<std::size_t>(node)];
  const int q = region.quadrant;
  const ibrw::RegionLayout& layout = q < 0 ? layout_ : quadrants_;
  int rx = region.region.value % layout_.columns(), ry = region.region.value / layout_.columns();
  if (q >= 0) rx = 2 * rx + q % 2, ry = 2 * ry + q / 2;
  layout.prepare(n.wb, rx, ry);
  for (const TileJob& t : region.tiles) {
    const Primitive& p = frame_.primitives[t.primitive];
    n.raster.warp(*frame_.images.at(p.image), p.tile, transforms_.at(p.image), p.mask);
    n.raster.rasterize(n.wb);
  }
  hole_pixels_ += n.recon.reconstruct(n.wb, layout, rx, ry, image_, &holes_).hole_pixels;
}

}  // namespace we::host
