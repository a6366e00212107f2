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

#include <cstddef>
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
// The queued records the quad setup reads, the footprint's corners they index (as doubles and as
// 32-bit words), and the record fields it writes (raster.hpp).
struct SetUpArrays {
  const std::int32_t* corner;
  const float* scale;
  const std::int32_t* first_row;
  const double* corner_doubles;
  const float* corner_floats;
  const std::int32_t* corner_ints;
  std::int32_t* ints;
  float* floats;
};
}  // namespace we::ibrw::simd
#endif

HWY_BEFORE_NAMESPACE();
namespace we::ibrw::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using simd::SetUpArrays;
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

// The quad setup (TileRasterizer::set_up_records, the scalar reference) of records [0, n), a
// record a lane: its corners gathered from the footprint, doubles for positions, the same lanes'
// 32-bit channels in half vectors. Each lane
// does the reference's operations in its order (std::min(a, b) is Min(b, a): the same operand
// wins at +0 against -0), so the fields are the reference's bit for bit. The queued arrays and the
// records hold whole vectors (capacity a multiple of 16), so the last vector runs past n freely.
void SetUpRecords(const SetUpArrays& a, std::size_t cap, std::size_t n) {
  using T = TileRasterizer;
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> di;
  const hn::Rebind<float, decltype(dd)> df;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  const std::size_t N = hn::Lanes(dd);
  const VD far2 = hn::Set(dd, 2.0 * double(1 << 24)), fix_bias = hn::Set(dd, double(1 << 26));
  const VD fix_scale = hn::Set(dd, 65536.0), half = hn::Set(dd, 0.5);
  const VI far2_i = hn::Set(di, 2 << 24), fix_off = hn::Set(di, (1 << 11) - (1 << 26));
  using T64 = hn::Rebind<std::int64_t, decltype(dd)>;
  const T64 d64;
  const VI five = hn::Set(di, std::int32_t(T::kCornerDoubles));
  const VI ten = hn::Set(di, std::int32_t(T::kCornerWords));
  for (std::size_t k = 0; k < n; k += N) {
    // Corner q's fields, gathered: its index into the footprint from the queue.
    VI word[4];
    hn::Vec<decltype(d64)> dbl[4];
    for (int q = 0; q < 4; ++q) {
      const VI idx = hn::LoadU(di, a.corner + std::size_t(q) * cap + k);
      word[q] = hn::Mul(idx, ten);
      dbl[q] = hn::PromoteTo(d64, hn::Mul(idx, five));
    }
    auto gx = [&](int q) { return hn::GatherIndex(dd, a.corner_doubles, dbl[q]); };
    auto gy = [&](int q) { return hn::GatherIndex(dd, a.corner_doubles + 1, dbl[q]); };
    const VD x00 = gx(0), y00 = gy(0), x10 = gx(1), y10 = gy(1), x01 = gx(2), y01 = gy(2), x11 = gx(3), y11 = gy(3);
    const VD x_lo = hn::Min(hn::Min(x11, x01), hn::Min(x10, x00)), x_hi = hn::Max(hn::Max(x11, x01), hn::Max(x10, x00));
    const VD y_lo = hn::Min(hn::Min(y11, y01), hn::Min(y10, y00)), y_hi = hn::Max(hn::Max(y11, y01), hn::Max(y10, y00));
    const VI ox = hn::Sub(hn::DemoteTo(di, hn::Add(x00, far2)), far2_i);
    const VI oy = hn::Sub(hn::DemoteTo(di, hn::Add(y00, far2)), far2_i);
    hn::StoreU(ox, di, a.ints + T::kOx * cap + k);
    hn::StoreU(oy, di, a.ints + T::kOy * cap + k);
    const VD oxd = hn::PromoteTo(dd, ox), oyd = hn::PromoteTo(dd, oy);
    hn::StoreU(hn::DemoteTo(df, hn::Sub(x_lo, oxd)), df, a.floats + T::kXlo * cap + k);
    hn::StoreU(hn::DemoteTo(df, hn::Sub(x_hi, oxd)), df, a.floats + T::kXhi * cap + k);
    hn::StoreU(hn::DemoteTo(df, hn::Sub(y_lo, oyd)), df, a.floats + T::kYlo * cap + k);
    hn::StoreU(hn::DemoteTo(df, hn::Sub(y_hi, oyd)), df, a.floats + T::kYhi * cap + k);
    auto fixed = [&](const VD& v, const VD& o) {
      return hn::Add(hn::DemoteTo(di, hn::Add(hn::Add(hn::Mul(hn::Sub(v, o), fix_scale), half), fix_bias)), fix_off);
    };
    auto colour = [&](int q, int ch) { return hn::GatherIndex(di, a.corner_ints + T::kChannelWord + ch, word[q]); };
    auto scale = [&](int f) { return hn::LoadU(df, a.scale + std::size_t(f) * cap + k); };
    const auto bias = scale(T::kBias), iu = scale(T::kIu), iv = scale(T::kIv), iuv = hn::Mul(iu, iv);
    auto qz = [&](int q) { return hn::Mul(hn::GatherIndex(df, a.corner_floats + T::kInvZWord, word[q]), bias); };
    const auto z00 = qz(0), z10 = qz(1), z01 = qz(2), z11 = qz(3);
    const auto down = hn::Ne(hn::LoadU(di, a.first_row + k), hn::Zero(di));
    auto channel = [&](int ch, const VI& c00, const VI& c10, const VI& c01, const VI& c11) {
      const VI top = hn::Sub(c10, c00);
      const VI dl = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, hn::Sub(c01, c00)), iv));
      const VI step = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, top), iu));
      const VI dstep = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, hn::Sub(hn::Sub(c11, c01), top)), iuv));
      hn::StoreU(hn::IfThenElse(down, hn::Add(c00, dl), c00), di, a.ints + std::size_t(T::kStart + ch) * cap + k);
      hn::StoreU(dl, di, a.ints + std::size_t(T::kDl + ch) * cap + k);
      hn::StoreU(hn::IfThenElse(down, hn::Add(step, dstep), step), di, a.ints + std::size_t(T::kStep + ch) * cap + k);
      hn::StoreU(dstep, di, a.ints + std::size_t(T::kDstep + ch) * cap + k);
    };
    channel(0, fixed(x00, oxd), fixed(x10, oxd), fixed(x01, oxd), fixed(x11, oxd));
    channel(1, fixed(y00, oyd), fixed(y10, oyd), fixed(y01, oyd), fixed(y11, oyd));
    channel(2, colour(0, 0), colour(1, 0), colour(2, 0), colour(3, 0));
    channel(3, colour(0, 1), colour(1, 1), colour(2, 1), colour(3, 1));
    channel(4, colour(0, 2), colour(1, 2), colour(2, 2), colour(3, 2));
    const auto fdown = hn::RebindMask(df, down);
    const auto dl_z = hn::Mul(hn::Sub(z01, z00), iv), step_z = hn::Mul(hn::Sub(z10, z00), iu);
    const auto dstep_z = hn::Mul(hn::Sub(hn::Sub(z11, z01), hn::Sub(z10, z00)), iuv);
    hn::StoreU(hn::IfThenElse(fdown, hn::Add(z00, dl_z), z00), df, a.floats + T::kStartZ * cap + k);
    hn::StoreU(dl_z, df, a.floats + T::kDlZ * cap + k);
    hn::StoreU(hn::IfThenElse(fdown, hn::Add(step_z, dstep_z), step_z), df, a.floats + T::kStepZ * cap + k);
    hn::StoreU(dstep_z, df, a.floats + T::kDstepZ * cap + k);
  }
}

}  // namespace we::ibrw::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace we::ibrw {

namespace {

using Kernel = std::int64_t (*)(const std::int32_t*, const float*, std::size_t, std::size_t, simd::Target);
using SetUp = void (*)(const simd::SetUpArrays&, std::size_t, std::size_t);

struct Compiled {
  SimdTarget target;
  Kernel kernel;
  SetUp set_up;
  bool supported;
};

// The compiled targets, best first, and whether this processor (and its OS) runs each.
const std::vector<Compiled>& compiled() {
  static const std::vector<Compiled> all = [] {
    __builtin_cpu_init();
    std::vector<Compiled> c;
#if HWY_TARGETS & HWY_AVX3
    c.push_back({{"AVX3"}, &N_AVX3::RasterizeRecords, &N_AVX3::SetUpRecords,
                 __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                     __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
                     __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2")});
#endif
#if HWY_TARGETS & HWY_AVX2
    c.push_back({{"AVX2"}, &N_AVX2::RasterizeRecords, &N_AVX2::SetUpRecords,
                 __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                     __builtin_cpu_supports("bmi2")});
#endif
#if HWY_TARGETS & HWY_SSE4
    c.push_back({{"SSE4"}, &N_SSE4::RasterizeRecords, &N_SSE4::SetUpRecords,
                 __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("ssse3") &&
                     __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("aes")});
#endif
    c.push_back({{hwy::TargetName(HWY_STATIC_TARGET)}, &HWY_STATIC_DISPATCH(RasterizeRecords),
                 &HWY_STATIC_DISPATCH(SetUpRecords), true});
    return c;
  }();
  return all;
}

// The best supported target, or the one named (std::invalid_argument when this processor has none
// of that name; `what` names the caller).
const Compiled& chosen(const char* target, const char* what) {
  static const Compiled& best = [] () -> const Compiled& {
    for (const Compiled& c : compiled())
      if (c.supported) return c;
    return compiled().back();
  }();
  if (!target) return best;
  for (const Compiled& c : compiled())
    if (c.supported && std::string_view(c.target.name) == target) return c;
  throw std::invalid_argument(std::string(what) + ": no SIMD target " + target + " here");
}

}  // namespace

std::vector<SimdTarget> simd_targets() {
  std::vector<SimdTarget> out;
  for (const Compiled& c : compiled())
    if (c.supported) out.push_back(c.target);
  return out;
}

void TileRasterizer::set_warp_target(const char* target) {
  if (!target) {
    warp_target_ = kBestTarget;
  } else if (std::string_view(target) == "reference") {
    warp_target_ = kReferenceSetUp;
  } else {
    warp_target_ = int(&chosen(target, "set_warp_target") - compiled().data());
  }
}

void TileRasterizer::set_up_records() {
  if (warp_target_ == kReferenceSetUp) {
    set_up_records_reference();
    return;
  }
  static const SetUp best = chosen(nullptr, "warp").set_up;
  const SetUp set_up = warp_target_ == kBestTarget ? best : compiled()[std::size_t(warp_target_)].set_up;
  static_assert(sizeof(Corner) == kCornerDoubles * sizeof(double) && offsetof(Corner, x) == 0 &&
                    offsetof(Corner, y) == sizeof(double) && offsetof(Corner, inv_z) == kInvZWord * 4 &&
                    offsetof(Corner, channel) == kChannelWord * 4,
                "the SIMD setup's gathers assume this corner layout");
  const auto* base = reinterpret_cast<const unsigned char*>(corners_.data());
  set_up({queued_corner_.data(), queued_scale_.data(), queued_first_row_.data(),
          reinterpret_cast<const double*>(base), reinterpret_cast<const float*>(base),
          reinterpret_cast<const std::int32_t*>(base), ints_.data(), floats_.data()},
         cap_, nrec_);
}

void TileRasterizer::rasterize(Warpbuffer& wb, const char* target) const {
  static const Kernel best = chosen(nullptr, "rasterize").kernel;
  const Kernel kernel = target ? chosen(target, "rasterize").kernel : best;
  if (nrec_ == 0 || wb.width() <= 0 || wb.height() <= 0) return;
  const simd::Target t{wb.inv_z_data(), wb.payload_data(), wb.x0(), wb.y0(), wb.width(), wb.height()};
  wb.add_arrivals(kernel(ints_.data(), floats_.data(), cap_, nrec_, t));
}

}  // namespace we::ibrw
#endif
