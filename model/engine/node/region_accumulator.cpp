// The sample processors' backlog, and the warpbuffer swap.
#include "model/engine/node/region_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace we::model {

RegionAccumulator::RegionAccumulator(sc_core::sc_module_name name, const EngineParams& p)
    : sc_module(name),
      contended_(p.contended()),
      subsample_cycles_(p.subsample_cycles),
      queue_depth_(p.queue_depth),
      swap_cycles_per_pixel_(p.clear_cycles_per_pixel + p.steal_cycles_per_pixel),
      cycles_(p),
      banks_(p.sample_processors) {
  for (int i = 0; i < banks_.processors(); ++i)
    processors_.push_back(std::make_unique<SampleProcessor>(("sample_processor_" + std::to_string(i)).c_str()));
}

void RegionAccumulator::new_frame(const sc_core::sc_time& t0) {
  busy0_.clear();
  for (const auto& sp : processors_) {
    busy0_.push_back(sp->busy_cycles());
    sp->free_at = t0;
  }
}

void RegionAccumulator::begin(const contract::RegionJob& region) {
  loads_.clear();
  if (contended_ && spread_) spread_->spread(region, banks_, loads_);
}

sc_core::sc_time RegionAccumulator::output(std::size_t k, const contract::TileJob& tile, const sc_core::sc_time& warped,
                                           const sc_core::sc_time& output) {
  sc_core::sc_time next = warped + output;
  if (!contended_) return next;
  const BankLoad* load = k < loads_.size() ? &loads_[k] : nullptr;
  if (!load) {  // evenly, the first (subsamples mod P) processors one more
    const auto procs = static_cast<std::uint64_t>(processors_.size());
    even_.assign(processors_.size(), tile.subsamples / procs);
    for (std::uint64_t p = 0; p < tile.subsamples % procs; ++p) ++even_[p];
    load = &even_;
  }
  const sc_core::sc_time queued = cycles_.cycles_time(static_cast<double>(queue_depth_ * subsample_cycles_));
  for (std::size_t p = 0; p < processors_.size(); ++p) {
    const std::uint64_t n = (*load)[p];
    if (n == 0) continue;
    SampleProcessor& sp = *processors_[p];
    sp.resolve(n, n * subsample_cycles_);
    sp.free_at = std::max(sp.free_at, warped) + cycles_.cycles_time(static_cast<double>(n * subsample_cycles_));
    if (sp.free_at > next + queued) next = sp.free_at - queued;  // its queue is full until then
  }
  return next;
}

sc_core::sc_time RegionAccumulator::drained(const sc_core::sc_time& done) const {
  sc_core::sc_time t = done;
  if (contended_)
    for (const auto& sp : processors_) t = std::max(t, sp->free_at);
  return t;
}

void RegionAccumulator::swapped(const sc_core::sc_time& at, std::uint64_t pixels) {
  if (!contended_) return;
  const sc_core::sc_time busy = cycles_.cycles_time(std::ceil(static_cast<double>(pixels) * swap_cycles_per_pixel_));
  for (const auto& sp : processors_) sp->free_at = at + busy;
}

std::uint64_t RegionAccumulator::busiest_cycles() const {
  std::uint64_t m = 0;
  for (std::size_t p = 0; p < processors_.size(); ++p)
    m = std::max(m, processors_[p]->busy_cycles() - (p < busy0_.size() ? busy0_[p] : 0));
  return m;
}

}  // namespace we::model
