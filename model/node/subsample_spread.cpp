// Interleaving warpbuffer locations over the sample processors, and the host frame's real spread.
#include "model/node/subsample_spread.hpp"

namespace we::model {

WarpbufferBanks::WarpbufferBanks(int processors) {
  for (int b = 1; b * b <= processors; ++b)
    if (processors % b == 0) b_ = b;
  a_ = processors / b_;
}

HostFrameSpread::HostFrameSpread(const config::Config& cfg) : cfg_(cfg), kp_(host::kernel_params(cfg)), raster_(kp_) {}

void HostFrameSpread::set_frame(const host::HostFrame& frame) {
  frame_ = &frame;
  layouts_ = host::FrameLayouts(cfg_, frame.camera, kp_);
}

void HostFrameSpread::spread(const host::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) {
  const host::FrameLayouts::Place at = layouts_.place(region);  // a split region's quadrant has its own
  const ibrw::WarpbufferBox core = at.layout.core(at.rx, at.ry);
  const int g = at.layout.guard;  // the region's warpbuffer, as RegionLayout::prepare lays it out
  BankCounter counter(banks, core.x0 - g, core.y0 - g, core.x1 - core.x0 + 2 * g, core.y1 - core.y0 + 2 * g);
  out.resize(region.tiles.size());
  for (std::size_t k = 0; k < region.tiles.size(); ++k) {
    const host::Primitive& p = frame_->primitives[region.tiles[k].primitive];
    raster_.warp(*frame_->images.at(p.image), p.tile, frame_->transforms.at(p.image), p.mask);
    counter.clear(out[k]);
    counter.count_into(&out[k]);
    raster_.rasterize(counter);
  }
}

}  // namespace we::model
