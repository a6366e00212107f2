// Sample-processor loads and the warpbuffer swap.
#include "model/engine/node/region_accumulator.hpp"

#include <algorithm>
#include <string>

namespace we::model {

RegionAccumulator::RegionAccumulator(sc_core::sc_module_name name, const EngineParams& p, ReconstructionBuffer& rb)
    : sc_module(name), rb_(rb), contended_(p.contended()), subsample_cycles_(p.subsample_cycles),
      banks_(p.sample_processors) {
  for (int p = 0; p < banks_.processors(); ++p)
    processors_.push_back(std::make_unique<SampleProcessor>(("sample_processor_" + std::to_string(p)).c_str()));
}

void RegionAccumulator::begin(const contract::RegionJob& region) {
  loads_.clear();
  if (contended_ && spread_) spread_->spread(region, banks_, loads_);
}

std::uint64_t RegionAccumulator::resolve_cycles(std::size_t k, const contract::TileJob& tile) {
  if (!contended_) return 0;
  const auto procs = static_cast<std::uint64_t>(processors_.size());
  std::uint64_t busiest = 0;
  if (k < loads_.size()) {
    for (std::size_t p = 0; p < processors_.size(); ++p) {
      const std::uint64_t c = loads_[k][p] * subsample_cycles_;
      processors_[p]->resolve(loads_[k][p], c);
      busiest = std::max(busiest, c);
    }
    return busiest;
  }
  // Evenly: the processors share the tile's stream, a partial cycle rounded up (the fluid model's
  // bound, so an even spread at the default rates costs exactly the warp array's output cycles).
  for (std::size_t p = 0; p < processors_.size(); ++p) {
    const std::uint64_t share = tile.subsamples / procs + (p < tile.subsamples % procs ? 1 : 0);
    processors_[p]->resolve(share, share * subsample_cycles_);
  }
  return (tile.subsamples * subsample_cycles_ + procs - 1) / procs;
}

void RegionAccumulator::new_frame() {
  busy0_.clear();
  for (const auto& p : processors_) busy0_.push_back(p->busy_cycles());
}

std::uint64_t RegionAccumulator::busiest_cycles() const {
  std::uint64_t m = 0;
  for (std::size_t p = 0; p < processors_.size(); ++p)
    m = std::max(m, processors_[p]->busy_cycles() - (p < busy0_.size() ? busy0_[p] : 0));
  return m;
}

}  // namespace we::model
