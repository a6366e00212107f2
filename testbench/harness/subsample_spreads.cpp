// The subsample spreads measured with the kernels: counted by the host's counting warps for the
// counts detail, by the renderer's workers for the image detail.
#include "testbench/harness/subsample_spreads.hpp"

#include <stdexcept>

namespace we::harness {

namespace {
int sample_processors(const config::Config& cfg) {
  return static_cast<int>(cfg.integer("region_accumulator.sample_processors"));
}
}  // namespace

HostFrameSpread::HostFrameSpread(const config::Config& cfg) : banks_(sample_processors(cfg)) {}

void HostFrameSpread::spread(const contract::RegionJob& region, const WarpbufferBanks& banks,
                             std::vector<BankLoad>& out) {
  const host::TileJobLoads& loads = frame_->loads;
  if (banks.processors() != loads.processors)
    throw std::logic_error(
        "HostFrameSpread: the frame's loads are not counted on the region accumulator's sample processors");
  out.resize(region.tiles.size());
  for (std::size_t k = 0; k < region.tiles.size(); ++k) {
    const std::uint64_t* l = loads.of(region, k);
    out[k].assign(l, l + loads.processors);
  }
}

RenderedLoads::RenderedLoads(const config::Config& cfg) : banks_(sample_processors(cfg)) {}

void RenderedLoads::pieces(const std::vector<std::size_t>& tiles) {
  loads_.resize(tiles.size());
  for (std::size_t j = 0; j < loads_.size(); ++j) loads_[j].resize(tiles[j]);
  counters_.resize(loads_.size());
}

void RenderedLoads::tile(std::size_t piece, std::size_t k, const ibrw::TileRasterizer& raster,
                         const host::FrameLayouts::Place& at) {
  // A piece's tiles come to one worker in order, so its first tile makes the piece's counter.
  if (k == 0) counters_[piece].emplace(host::bank_counter(banks_, at));
  BankLoad& load = loads_[piece][k];
  load.resize(static_cast<std::size_t>(banks_.processors()));
  host::count_banks(raster, *counters_[piece], load.data());
}

void RenderedSpread::set_frame(const host::FrameRenderer& renderer, const RenderedLoads& loads) {
  renderer_ = &renderer;
  loads_ = &loads;
}

void RenderedSpread::spread(const contract::RegionJob& region, const WarpbufferBanks& banks,
                            std::vector<BankLoad>& out) {
  if (banks.processors() != loads_->processors())
    throw std::logic_error("RenderedSpread: the region accumulator's sample processors are not the config's");
  const std::size_t j = renderer_->index(region);
  renderer_->wait(j);
  out = loads_->of(j);
}

}  // namespace we::harness
