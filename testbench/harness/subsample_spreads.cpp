// The subsample spreads measured with the kernels: warped again for the counts detail, counted by
// the renderer's workers for the image detail.
#include "testbench/harness/subsample_spreads.hpp"

#include <stdexcept>

namespace we::harness {

BankCounter bank_counter(const WarpbufferBanks& banks, const host::FrameLayouts::Place& at) {
  const ibrw::WarpbufferBox core = at.layout.core(at.rx, at.ry);
  const int g = at.layout.guard;
  return BankCounter(banks, core.x0 - g, core.y0 - g, core.x1 - core.x0 + 2 * g, core.y1 - core.y0 + 2 * g);
}

void count_banks(const ibrw::TileRasterizer& raster, BankCounter& counter, BankLoad& load) {
  counter.clear(load);
  counter.count_into(&load);
  raster.rasterize(counter);
}

HostFrameSpread::HostFrameSpread(const config::Config& cfg) : cfg_(cfg), kp_(host::kernel_params(cfg)), raster_(kp_) {}

void HostFrameSpread::set_frame(const host::HostFrame& frame) {
  frame_ = &frame;
  layouts_ = host::FrameLayouts(cfg_, frame.camera, kp_);
}

void HostFrameSpread::spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) {
  const host::FrameLayouts::Place at = layouts_.place(region);  // a split region's quadrant has its own
  BankCounter counter = bank_counter(banks, at);
  out.resize(region.tiles.size());
  for (std::size_t k = 0; k < region.tiles.size(); ++k) {
    const host::SelectedPrimitive& p = frame_->primitives[region.tiles[k].primitive];
    raster_.warp(*frame_->images.at(p.image), p.tile, frame_->transforms.at(p.image), p.mask);
    count_banks(raster_, counter, out[k]);
  }
}

RenderedLoads::RenderedLoads(const config::Config& cfg)
    : banks_(static_cast<int>(cfg.integer("region_accumulator.sample_processors"))) {}

void RenderedLoads::pieces(const std::vector<std::size_t>& tiles) {
  loads_.resize(tiles.size());
  for (std::size_t j = 0; j < loads_.size(); ++j) loads_[j].resize(tiles[j]);
  counters_.resize(loads_.size());
}

void RenderedLoads::tile(std::size_t piece, std::size_t k, const ibrw::TileRasterizer& raster,
                         const host::FrameLayouts::Place& at) {
  // A piece's tiles come to one worker in order, so its first tile makes the piece's counter.
  if (k == 0) counters_[piece].emplace(bank_counter(banks_, at));
  count_banks(raster, *counters_[piece], loads_[piece][k]);
}

void RenderedSpread::set_frame(const host::FrameRenderer& renderer, const RenderedLoads& loads) {
  renderer_ = &renderer;
  loads_ = &loads;
}

void RenderedSpread::spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) {
  if (banks.processors() != loads_->processors())
    throw std::logic_error("RenderedSpread: the region accumulator's sample processors are not the config's");
  const std::size_t j = renderer_->index(region);
  renderer_->wait(j);
  out = loads_->of(j);
}

}  // namespace we::harness
