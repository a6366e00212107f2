// The SIMD path of forward rasterization into a warpbuffer: one record a lane (raster.hpp), through
// Highway's operations compiled for SSE4, AVX2 and AVX-512 (and the baseline), the best the
// processor has chosen at run time (never -march=native). The choice is our own CPUID check, not
// libhwy's dispatcher, so nothing links libhwy.so (whose start-up timer code valgrind cannot run).
// TileRasterizer::rasterize(Sink&) is the scalar reference; the tests compare the two bit for bit.
#ifndef HWY_TARGETS
#define HWY_TARGETS (HWY_AVX3 | HWY_AVX2 | HWY_SSE4 | HWY_STATIC_TARGET)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/ibrw/raster_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "model/ibrw/raster.hpp"

#include <stdexcept>
#include <string>
#include <string_view>

#ifndef WE_IBRW_RASTER_SIMD_ONCE
#define WE_IBRW_RASTER_SIMD_ONCE
namespace we::ibrw::simd {
// The warpbuffer's stores and extent, as every target's kernel takes them.
struct Target {
  float* z;
  std::uint32_t* payload;
  std::int32_t x0, y0, width, height;
};
}  // namespace we::ibrw::simd
#endif

HWY_BEFORE_NAMESPACE();
namespace we::ibrw::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using simd::Target;

// Records [0, n) of the arrays (field stride cap) into the warpbuffer; returns the arrivals.
std::int64_t RasterizeRecords(const std::int32_t* ints, const float* floats, std::size_t cap, std::size_t n,
                              Target t) {
  using T = TileRasterizer;
  const hn::ScalableTag<std::int32_t> di;
  const hn::RebindToUnsigned<decltype(di)> du;
  const hn::RebindToFloat<decltype(di)> df;
  using VI = hn::Vec<decltype(di)>;
  using VF = hn::Vec<decltype(df)>;
  const std::size_t N = hn::Lanes(di);
  const VF pad = hn::Set(df, 0.125f), wf = hn::Set(df, float(t.width)), hf = hn::Set(df, float(t.height));
  const VI vw = hn::Set(di, t.width);
  const auto uw = hn::Set(du, std::uint32_t(t.width)), uh = hn::Set(du, std::uint32_t(t.height));
  const VI byte = hn::Set(di, 0xFF), nibble = hn::Set(di, 15);
  HWY_ALIGN std::int32_t idx_lanes[hn::MaxLanes(di)];
  HWY_ALIGN std::int32_t pay_lanes[hn::MaxLanes(di)];
  HWY_ALIGN float z_lanes[hn::MaxLanes(df)];
  std::int64_t arrivals = 0;
  auto int_field = [&](int f, std::size_t k) { return hn::LoadU(di, ints + std::size_t(f) * cap + k); };
  auto float_field = [&](int f, std::size_t k) { return hn::LoadU(df, floats + std::size_t(f) * cap + k); };
  for (std::size_t k = 0; k < n; k += N) {
    const auto live = hn::FirstN(di, n - k);
    const VI dx = hn::Sub(int_field(T::kOx, k), hn::Set(di, t.x0));
    const VI dy = hn::Sub(int_field(T::kOy, k), hn::Set(di, t.y0));
    const VF fdx = hn::ConvertTo(df, dx), fdy = hn::ConvertTo(df, dy);
    // The reference's cull: a record whose corners' bounds miss the sink (by more than pad).
    const auto outside = hn::Or(hn::Or(hn::Lt(hn::Add(fdx, float_field(T::kXhi, k)), hn::Neg(pad)),
                                       hn::Lt(hn::Add(fdy, float_field(T::kYhi, k)), hn::Neg(pad))),
                                hn::Or(hn::Ge(hn::Add(fdx, float_field(T::kXlo, k)), hn::Add(wf, pad)),
                                       hn::Ge(hn::Add(fdy, float_field(T::kYlo, k)), hn::Add(hf, pad))));
    const auto active = hn::AndNot(hn::RebindMask(di, outside), live);
    if (hn::AllFalse(di, active)) continue;
    const VI nu = hn::IfThenElseZero(active, int_field(T::kNu, k));
    const VI nv = hn::IfThenElseZero(active, int_field(T::kNv, k));
    const int max_nu = hn::GetLane(hn::MaxOfLanes(di, nu)), max_nv = hn::GetLane(hn::MaxOfLanes(di, nv));
    // Left end of the row and the step along it, per lane; the row's changes.
    VI lx_ = hn::Add(int_field(T::kStart, k), hn::ShiftLeft<16>(dx));
    VI ly_ = hn::Add(int_field(T::kStart + 1, k), hn::ShiftLeft<16>(dy));
    VI lr = int_field(T::kStart + 2, k), lg = int_field(T::kStart + 3, k), lb = int_field(T::kStart + 4, k);
    VF lz = float_field(T::kStartZ, k);
    VI sx = int_field(T::kStep, k), sy = int_field(T::kStep + 1, k), sr = int_field(T::kStep + 2, k),
       sg = int_field(T::kStep + 3, k), sb = int_field(T::kStep + 4, k);
    VF sz = float_field(T::kStepZ, k);
    const VI dlx = int_field(T::kDl, k), dly = int_field(T::kDl + 1, k), dlr = int_field(T::kDl + 2, k),
             dlg = int_field(T::kDl + 3, k), dlb = int_field(T::kDl + 4, k);
    const VF dlz = float_field(T::kDlZ, k);
    const VI ddx = int_field(T::kDstep, k), ddy = int_field(T::kDstep + 1, k), ddr = int_field(T::kDstep + 2, k),
             ddg = int_field(T::kDstep + 3, k), ddb = int_field(T::kDstep + 4, k);
    const VF ddz = float_field(T::kDstepZ, k);
    for (int l = 0; l < max_nv; ++l) {
      const auto row = hn::Lt(hn::Set(di, l), nv);
      VI px = lx_, py = ly_, pr = lr, pg = lg, pb = lb;
      VF pz = lz;
      for (int c = 0; c < max_nu; ++c) {
        const VI lxv = hn::ShiftRight<16>(px), lyv = hn::ShiftRight<16>(py);
        const auto inside = hn::And(hn::And(row, hn::Lt(hn::Set(di, c), nu)),
                                    hn::RebindMask(di, hn::And(hn::Lt(hn::BitCast(du, lxv), uw),
                                                               hn::Lt(hn::BitCast(du, lyv), uh))));
        if (!hn::AllFalse(di, inside)) {
          arrivals += std::int64_t(hn::CountTrue(di, inside));
          const VI idx = hn::IfThenElseZero(inside, hn::Add(hn::Mul(lyv, vw), lxv));
          const VF old = hn::GatherIndex(df, t.z, idx);
          const auto wins = hn::And(inside, hn::RebindMask(di, hn::Ge(pz, old)));
          if (!hn::AllFalse(di, wins)) {
            // The payload as SubsamplePayload::pack makes it from the channels.
            const VI packed = hn::Or(
                hn::Or(hn::And(hn::ShiftRight<13>(pr), byte), hn::ShiftLeft<8>(hn::And(hn::ShiftRight<13>(pg), byte))),
                hn::Or(hn::ShiftLeft<16>(hn::And(hn::ShiftRight<13>(pb), byte)),
                       hn::Or(hn::ShiftLeft<24>(hn::And(hn::ShiftRight<12>(px), nibble)),
                              hn::ShiftLeft<28>(hn::And(hn::ShiftRight<12>(py), nibble)))));
            hn::Store(idx, di, idx_lanes);
            hn::Store(packed, di, pay_lanes);
            hn::Store(pz, df, z_lanes);
            std::uint8_t bits[(hn::MaxLanes(di) + 7) / 8 > 8 ? (hn::MaxLanes(di) + 7) / 8 : 8] = {};
            hn::StoreMaskBits(di, wins, bits);
            std::uint64_t m = 0;
            for (std::size_t b = 0; b < (N + 7) / 8; ++b) m |= std::uint64_t(bits[b]) << (8 * b);
            for (; m; m &= m - 1) {
              const int lane = __builtin_ctzll(m);
              const std::size_t i = std::size_t(idx_lanes[lane]);
              const float zn = z_lanes[lane];
              const std::uint32_t pn = std::uint32_t(pay_lanes[lane]);
              // The reference's test against the location as it is now (another lane may have won it).
              if (zn >= t.z[i] && (zn > t.z[i] || pn < t.payload[i])) {
                t.z[i] = zn;
                t.payload[i] = pn;
              }
            }
          }
        }
        px = hn::Add(px, sx);
        py = hn::Add(py, sy);
        pr = hn::Add(pr, sr);
        pg = hn::Add(pg, sg);
        pb = hn::Add(pb, sb);
        pz = hn::Add(pz, sz);
      }
      lx_ = hn::Add(lx_, dlx);
      ly_ = hn::Add(ly_, dly);
      lr = hn::Add(lr, dlr);
      lg = hn::Add(lg, dlg);
      lb = hn::Add(lb, dlb);
      lz = hn::Add(lz, dlz);
      sx = hn::Add(sx, ddx);
      sy = hn::Add(sy, ddy);
      sr = hn::Add(sr, ddr);
      sg = hn::Add(sg, ddg);
      sb = hn::Add(sb, ddb);
      sz = hn::Add(sz, ddz);
    }
  }
  return arrivals;
}

}  // namespace we::ibrw::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace we::ibrw {

namespace {

using Kernel = std::int64_t (*)(const std::int32_t*, const float*, std::size_t, std::size_t, simd::Target);

struct Compiled {
  SimdTarget target;
  Kernel kernel;
  bool supported;
};

// The compiled targets, best first, and whether this processor (and its OS) runs each.
const std::vector<Compiled>& compiled() {
  static const std::vector<Compiled> all = [] {
    __builtin_cpu_init();
    std::vector<Compiled> c;
#if HWY_TARGETS & HWY_AVX3
    c.push_back({{"AVX3"}, &N_AVX3::RasterizeRecords,
                 __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                     __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
                     __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2")});
#endif
#if HWY_TARGETS & HWY_AVX2
    c.push_back({{"AVX2"}, &N_AVX2::RasterizeRecords,
                 __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                     __builtin_cpu_supports("bmi2")});
#endif
#if HWY_TARGETS & HWY_SSE4
    c.push_back({{"SSE4"}, &N_SSE4::RasterizeRecords,
                 __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("ssse3") &&
                     __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("aes")});
#endif
    c.push_back({{hwy::TargetName(HWY_STATIC_TARGET)}, &HWY_STATIC_DISPATCH(RasterizeRecords), true});
    return c;
  }();
  return all;
}

}  // namespace

std::vector<SimdTarget> simd_targets() {
  std::vector<SimdTarget> out;
  for (const Compiled& c : compiled())
    if (c.supported) out.push_back(c.target);
  return out;
}

void TileRasterizer::rasterize(Warpbuffer& wb, const char* target) const {
  static const Kernel best = [] {
    for (const Compiled& c : compiled())
      if (c.supported) return c.kernel;
    return compiled().back().kernel;
  }();
  Kernel kernel = best;
  if (target) {
    kernel = nullptr;
    for (const Compiled& c : compiled())
      if (c.supported && std::string_view(c.target.name) == target) kernel = c.kernel;
    if (!kernel) throw std::invalid_argument(std::string("rasterize: no SIMD target ") + target + " here");
  }
  if (nrec_ == 0 || wb.width() <= 0 || wb.height() <= 0) return;
  const simd::Target t{wb.inv_z_data(), wb.payload_data(), wb.x0(), wb.y0(), wb.width(), wb.height()};
  wb.add_arrivals(kernel(ints_.data(), floats_.data(), cap_, nrec_, t));
}

}  // namespace we::ibrw
#endif
