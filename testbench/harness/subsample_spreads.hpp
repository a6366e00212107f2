// The measured subsample spreads the engine's region accumulator asks for (model/engine/node/
// subsample_spread.hpp): where each tile's subsamples land among the sample processors, counted
// with the kernels from a warp the host makes anyway. They read the host's frames and renderer, so
// they live here, where host and engine are wired together, not in the engine.
#pragma once

#include <optional>
#include <vector>

#include "host/bank_loads.hpp"
#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "model/config/config.hpp"
#include "model/engine/node/subsample_spread.hpp"

namespace we::harness {

using model::BankLoad;
using model::SubsampleSpread;
using model::WarpbufferBanks;

// The real spread of the host's current frame at the counts detail: the loads HostModel::plan
// counted from the counting warps (HostFrame::loads), handed over, so no tile is warped twice.
// The frames must be planned with banks().
class HostFrameSpread final : public SubsampleSpread {
 public:
  explicit HostFrameSpread(const config::Config& cfg);
  // The sample processors plan() is to count the loads on (region_accumulator.sample_processors).
  const WarpbufferBanks& banks() const { return banks_; }
  // The frame whose regions spread() is asked about next; it must live while they are.
  void set_frame(const host::HostFrame& frame) { frame_ = &frame; }
  void spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

 private:
  WarpbufferBanks banks_;
  const host::HostFrame* frame_ = nullptr;
};

// The sample-processor loads of a frame a FrameRenderer renders (the image detail), counted in the
// workers' pass from the warp that rasterizes each tile into its piece, so no tile is warped twice.
// One a frame: a frame's first pass (HostModel::plan) may run while the engine simulates the one
// before. The loads are those HostModel::plan counts at the counts detail.
class RenderedLoads final : public host::TileObserver {
 public:
  explicit RenderedLoads(const config::Config& cfg);
  void pieces(const std::vector<std::size_t>& tiles) override;
  void tile(std::size_t piece, std::size_t k, const ibrw::TileRasterizer& raster,
            const host::FrameLayouts::Place& at) override;
  int processors() const { return banks_.processors(); }
  // Piece `piece`'s loads, tile by tile (once it is rendered).
  const std::vector<BankLoad>& of(std::size_t piece) const { return loads_[piece]; }

 private:
  WarpbufferBanks banks_;
  std::vector<std::vector<BankLoad>> loads_;                // per piece, per tile
  std::vector<std::optional<host::BankCounter>> counters_;  // per piece, made at its first tile
};

// The real spread of the frame the engine simulates at the image detail: its renderer's loads.
// spread() waits until the region's job is rendered.
class RenderedSpread final : public SubsampleSpread {
 public:
  // The frame whose regions spread() is asked about next (after renderer.start); both must live
  // while they are.
  void set_frame(const host::FrameRenderer& renderer, const RenderedLoads& loads);
  void spread(const contract::RegionJob& region, const WarpbufferBanks& banks, std::vector<BankLoad>& out) override;

 private:
  const host::FrameRenderer* renderer_ = nullptr;
  const RenderedLoads* loads_ = nullptr;
};

}  // namespace we::harness
