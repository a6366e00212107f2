// The SIMD paths of the warp array (raster_simd-inl.h's kernels) compiled for Highway's targets
// (foreach_target.h: its default list for the architecture, never -march=native) and dispatched by
// Highway: HWY_DYNAMIC_DISPATCH to the best the processor runs, or the target set_warp_target or
// rasterize names, by its index in the HWY_EXPORT tables. One target only (HWY_COMPILE_ONLY_STATIC,
// the callgrind preset) makes the dispatch static, and then nothing needs libhwy.so.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/ibrw/raster_simd-inl.h"
#include "model/ibrw/raster_simd.hpp"

#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "model/ibrw/raster.hpp"
#include "model/ibrw/raster_simd-inl.h"
#include "model/ibrw/raster_soa.hpp"

#if HWY_ONCE
namespace we::ibrw {

HWY_EXPORT(RasterizeRecords);
HWY_EXPORT(SetUpRecords);
HWY_EXPORT(WarpTile);
HWY_EXPORT(LandedRegions);
HWY_EXPORT(FootprintEdgesWithin);
HWY_EXPORT(LeastInvZ);

// Kernel FN of the target `index` names: the best (kBestTarget, Highway's choice) or an index into
// the HWY_EXPORT tables (table_index).
#define WE_IBRW_KERNEL(FN, index) ((index) < 0 ? &HWY_DYNAMIC_DISPATCH(FN) : HWY_DISPATCH_TABLE(FN)[index])

namespace {

// The compiled targets this processor runs, best first: hwy::SupportedAndGeneratedTargets, but
// through HWY_SUPPORTED_TARGETS, a constant when one target is compiled (no call into libhwy.so).
std::vector<std::int64_t> runnable_targets() {
  std::vector<std::int64_t> out;
  for (std::int64_t t = HWY_SUPPORTED_TARGETS & HWY_TARGETS; t != 0; t &= t - 1) out.push_back(t & -t);
  return out;
}

// The index of the target named in the HWY_EXPORT tables, as HWY_DYNAMIC_DISPATCH computes it for
// its choice (hwy::ChosenTarget, here a local one: the choice is per call, not process-wide as
// hwy::SetSupportedTargetsForTest's). std::invalid_argument when this processor runs no compiled
// target of that name (`what` names the caller).
int table_index(const char* name, const char* what) {
  for (const std::int64_t t : runnable_targets()) {
    if (std::string_view(hwy::TargetName(t)) != name) continue;
#if (HWY_TARGETS & (HWY_TARGETS - 1)) == 0
    return 0;  // one target: HWY_EXPORT's tables have one entry
#else
    hwy::ChosenTarget chosen;
    chosen.Update(t);
    return int(chosen.GetIndex());
#endif
  }
  throw std::invalid_argument(std::string(what) + ": no SIMD target " + name + " here");
}

}  // namespace

std::vector<SimdTarget> simd_targets() {
  std::vector<SimdTarget> out;
  for (const std::int64_t t : runnable_targets()) out.push_back({hwy::TargetName(t)});
  return out;
}

void TileRasterizer::set_warp_target(const char* target) {
  if (!target) {
    warp_target_ = kBestTarget;
  } else if (std::string_view(target) == "reference") {
    warp_target_ = kReferenceWarp;
  } else {
    warp_target_ = table_index(target, "set_warp_target");
  }
}

TileWarpCounts TileRasterizer::simd_warp_footprint(const DepthImage& ref, const TileCoord& tile, const WarpTransform& w,
                                                   const std::uint8_t* mask, int ni, int nj, Stage stage) {
  static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "the SIMD warp reads colours as 3 floats a sample");
  const std::size_t first = std::size_t(tile.j0) * std::size_t(ref.width()) + std::size_t(tile.i0);
  simd::WarpArrays a{};
  a.z = ref.depth.data() + first;
  a.rgb = reinterpret_cast<const float*>(ref.color.rgb.data()) + 3 * first;
  a.image_width = ref.width();
  a.fw = fw_;
  a.fh = fh_;
  a.ni = ni;
  a.nj = nj;
  a.stride = stride_;
  a.mask = mask;
  a.mask_stride = tile.size;
  // warp_grid_each's start and steps.
  const glm::dvec3 row = w.A * glm::dvec3(tile.i0 + 0.5, tile.j0 + 0.5, 1.0), du = w.A[0], dv = w.A[1];
  for (int c = 0; c < 3; ++c) {
    a.row[c] = row[c];
    a.du[c] = du[c];
    a.dv[c] = dv[c];
    a.b[c] = w.b[c];
  }
  a.hither = params_.hither;
  a.max_edge = std::min(params_.max_edge_locations, 255.0);
  a.max_step = params_.max_disparity_step;
  a.splat = params_.reconstruction == Reconstruction::splat;
  a.set_up = stage == Stage::set_up;
  a.footprint_only = stage == Stage::footprint;
  a.d = fp_.d.data();
  a.x = fp_.x.data();
  a.y = fp_.y.data();
  a.inv_z = fp_.inv_z.data();
  for (int c = 0; c < 3; ++c) a.channel[c] = fp_.channel[c].data();
  a.valid = fp_.valid.data();
  a.far = fp_.far.data();
  a.ax = scratch_.data();
  a.own = own_.data();
  a.q00 = queued_.data() + soa::kQ00 * cap_;
  a.qcode = queued_.data() + soa::kQCode * cap_;
  a.qnu = queued_.data() + soa::kQNu * cap_;
  a.qnv = queued_.data() + soa::kQNv * cap_;
  WE_IBRW_KERNEL(WarpTile, warp_target_)(a);
  nrec_ = a.nrec;
  return {int(a.samples), a.subsamples};
}

bool TileRasterizer::footprint_edges_within(double limit) const {
  if (warp_target_ == kReferenceWarp) return footprint_edges_within_reference(limit);
  return WE_IBRW_KERNEL(FootprintEdgesWithin, warp_target_)(fp_.x.data(), fp_.y.data(), fw_, fh_, stride_, limit);
}

float TileRasterizer::least_inv_z(int a0, int b0, int a1, int b1) const {
  if (warp_target_ == kReferenceWarp) return least_inv_z_reference(a0, b0, a1, b1);
  return WE_IBRW_KERNEL(LeastInvZ, warp_target_)(fp_.inv_z.data(), stride_, a0, b0, a1, b1);
}

void TileRasterizer::simd_landed_regions(int ni, int nj, const std::uint8_t* mask, int mask_stride,
                                         LandedRegionCollector& c) {
  const simd::LandedArrays a{fp_.x.data(), fp_.y.data(), fp_.valid.data(), mask,       mask_stride,
                             ni,           nj,           stride_,          own_.data()};
  WE_IBRW_KERNEL(LandedRegions, warp_target_)(a, c);
}

void TileRasterizer::set_up_records() {
  const simd::SetUpArrays a{queued_.data() + soa::kQ00 * cap_,
                            queued_.data() + soa::kQCode * cap_,
                            queued_.data() + soa::kQNu * cap_,
                            queued_.data() + soa::kQNv * cap_,
                            stride_,
                            fp_.x.data(),
                            fp_.y.data(),
                            fp_.inv_z.data(),
                            {fp_.channel[0].data(), fp_.channel[1].data(), fp_.channel[2].data()},
                            recip_,
                            log2_,
                            float(params_.density_bias),
                            ints_.data(),
                            floats_.data()};
  WE_IBRW_KERNEL(SetUpRecords, warp_target_)(a, cap_, nrec_);
}

void TileRasterizer::rasterize(Warpbuffer& wb, const char* target) const {
  const int index = target ? table_index(target, "rasterize") : kBestTarget;
  if (nrec_ == 0 || wb.width() <= 0 || wb.height() <= 0) return;
  const simd::Target t{wb.inv_z_data(), wb.payload_data(), wb.x0(), wb.y0(), wb.width(), wb.height()};
  wb.add_arrivals(WE_IBRW_KERNEL(RasterizeRecords, index)(ints_.data(), floats_.data(), cap_, nrec_, t));
}

}  // namespace we::ibrw
#endif
