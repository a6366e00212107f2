// The per-target kernels of the warp array (raster_simd.cpp includes this once a Highway target
// through foreach_target.h): the tile warp (footprint, quad decision and quad setup, a sample or a
// record a lane) and forward rasterization into a warpbuffer (a record a lane). TileRasterizer's
// rasterize(Sink&), warp_tile_reference and set_up_records_reference are the scalar references;
// the tests compare every target with them bit for bit.
// Highway's per-target include guard: toggled by foreach_target.h for each target.
#if defined(WE_IBRW_RASTER_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef WE_IBRW_RASTER_SIMD_INL_H_
#undef WE_IBRW_RASTER_SIMD_INL_H_
#else
#define WE_IBRW_RASTER_SIMD_INL_H_
#endif

#include <hwy/highway.h>

#include <cstddef>
#include <cstdint>

#include "model/ibrw/raster.hpp"
#include "model/ibrw/raster_simd.hpp"
#include "model/ibrw/raster_soa.hpp"

HWY_BEFORE_NAMESPACE();
namespace we::ibrw::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using simd::LandedArrays;
using simd::SetUpArrays;
using simd::Target;
using simd::WarpArrays;

// A mask's lanes as bits (lane l at bit l), for masks of up to 8 lanes.
template <class D>
unsigned MaskBits(D d, hn::Mask<D> m) {
  static_assert(hn::MaxLanes(d) <= 8, "masks of up to 8 lanes");
  std::uint8_t bits[8] = {};
  hn::StoreMaskBits(d, m, bits);
  return unsigned(bits[0]);
}

// Records [0, n) of the arrays (field stride cap) into the warpbuffer; returns the arrivals. One
// body, as the three hot kernels here are: their vectors stay in registers across the steps, which
// calls between functions per target would spill.
std::int64_t RasterizeRecords(const std::int32_t* ints, const float* floats, std::size_t cap, std::size_t n, Target t) {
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
    const VI dx = hn::Sub(int_field(soa::kOx, k), hn::Set(di, t.x0));
    const VI dy = hn::Sub(int_field(soa::kOy, k), hn::Set(di, t.y0));
    const VF fdx = hn::ConvertTo(df, dx), fdy = hn::ConvertTo(df, dy);
    // The reference's cull: a record whose corners' bounds miss the sink (by more than pad).
    const auto outside = hn::Or(hn::Or(hn::Lt(hn::Add(fdx, float_field(soa::kXhi, k)), hn::Neg(pad)),
                                       hn::Lt(hn::Add(fdy, float_field(soa::kYhi, k)), hn::Neg(pad))),
                                hn::Or(hn::Ge(hn::Add(fdx, float_field(soa::kXlo, k)), hn::Add(wf, pad)),
                                       hn::Ge(hn::Add(fdy, float_field(soa::kYlo, k)), hn::Add(hf, pad))));
    const auto active = hn::AndNot(hn::RebindMask(di, outside), live);
    if (hn::AllFalse(di, active)) continue;
    const VI nu = hn::IfThenElseZero(active, int_field(soa::kNu, k));
    const VI nv = hn::IfThenElseZero(active, int_field(soa::kNv, k));
    const int max_nu = hn::GetLane(hn::MaxOfLanes(di, nu)), max_nv = hn::GetLane(hn::MaxOfLanes(di, nv));
    // Left end of the row and the step along it, per lane; the row's changes.
    VI lx_ = hn::Add(int_field(soa::kStart, k), hn::ShiftLeft<16>(dx));
    VI ly_ = hn::Add(int_field(soa::kStart + 1, k), hn::ShiftLeft<16>(dy));
    VI lr = int_field(soa::kStart + 2, k), lg = int_field(soa::kStart + 3, k), lb = int_field(soa::kStart + 4, k);
    VF lz = float_field(soa::kStartZ, k);
    VI sx = int_field(soa::kStep, k), sy = int_field(soa::kStep + 1, k), sr = int_field(soa::kStep + 2, k),
       sg = int_field(soa::kStep + 3, k), sb = int_field(soa::kStep + 4, k);
    VF sz = float_field(soa::kStepZ, k);
    const VI dlx = int_field(soa::kDl, k), dly = int_field(soa::kDl + 1, k), dlr = int_field(soa::kDl + 2, k),
             dlg = int_field(soa::kDl + 3, k), dlb = int_field(soa::kDl + 4, k);
    const VF dlz = float_field(soa::kDlZ, k);
    const VI ddx = int_field(soa::kDstep, k), ddy = int_field(soa::kDstep + 1, k), ddr = int_field(soa::kDstep + 2, k),
             ddg = int_field(soa::kDstep + 3, k), ddb = int_field(soa::kDstep + 4, k);
    const VF ddz = float_field(soa::kDstepZ, k);
    for (int l = 0; l < max_nv; ++l) {
      const auto row = hn::Lt(hn::Set(di, l), nv);
      VI px = lx_, py = ly_, pr = lr, pg = lg, pb = lb;
      VF pz = lz;
      for (int c = 0; c < max_nu; ++c) {
        const VI lxv = hn::ShiftRight<16>(px), lyv = hn::ShiftRight<16>(py);
        const auto inside =
            hn::And(hn::And(row, hn::Lt(hn::Set(di, c), nu)),
                    hn::RebindMask(di, hn::And(hn::Lt(hn::BitCast(du, lxv), uw), hn::Lt(hn::BitCast(du, lyv), uh))));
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

// The footprint warp and the quad decision of one tile (TileRasterizer::warp_tile_reference, the
// scalar reference), a sample a lane in doubles. Footprint: disparity_of's division, the
// incremental warp (A (u, v, 1) summed along the row in scalar, in warp_grid_each's order; d b, the
// hither test and the division in lanes), corners as structure of arrays; with the setup also far
// and the colour's 8.13 fixed point (colours are finite: the reference's clamp and this one differ
// only at NaN). Decision: along a row of owned samples, disparities_connect, the Chebyshev edge
// lengths (std::max's operand order: (a < b) ? b : a), the integer ceil factor, the subsample
// count; records queued in the reference's order, by a compress-store when no lane has a left
// edge, else lane by lane. Every lane does the reference's double operations in its order.
void WarpTile(WarpArrays& a) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> di;
  const hn::Rebind<float, decltype(dd)> df;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  using MD = hn::Mask<decltype(dd)>;
  const int N = int(hn::Lanes(dd));
  const std::size_t s = std::size_t(a.stride);
  double *axx = a.ax, *axy = a.ax + s + 16, *axz = a.ax + 2 * (s + 16);
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0);
  const VD bx = hn::Set(dd, a.b[0]), by = hn::Set(dd, a.b[1]), bz = hn::Set(dd, a.b[2]), hither = hn::Set(dd, a.hither);
  const VD far = hn::Set(dd, double(1 << 24));
  const auto f255 = hn::Set(df, 255.0f), fhalf = hn::Set(df, 0.5f), f8192 = hn::Set(df, 8192.0f);
  const VI ione = hn::Set(di, 1);
  HWY_ALIGN float zbuf[16];
  HWY_ALIGN float cbuf[48];
  const hn::Rebind<std::int64_t, decltype(dd)> d64;
  // Masks kept in memory as 64-bit words of all bits or none, and as 32-bit 0 or 1.
  auto store_mask = [&](const MD& m, std::int64_t* p) { hn::StoreU(hn::BitCast(d64, hn::VecFromMask(dd, m)), d64, p); };
  auto load_mask = [&](const std::int64_t* p) { return hn::MaskFromVec(hn::BitCast(dd, hn::LoadU(d64, p))); };
  auto as_int = [&](const MD& m) { return hn::DemoteTo(di, hn::IfThenElseZero(m, one)); };
  auto mask_bits = [&](const MD& m) { return MaskBits(dd, m); };
  // The footprint's rows are far apart in the reference image: ask for all their cache lines
  // first, so that their misses overlap instead of stalling a row at a time.
  for (int j = 0; j < a.fh; ++j) {
    const char* zr = reinterpret_cast<const char*>(a.z + std::ptrdiff_t(j) * a.image_width);
    for (std::ptrdiff_t o = 0; o < std::ptrdiff_t(a.fw) * 4; o += 64) __builtin_prefetch(zr + o);
    __builtin_prefetch(zr + std::ptrdiff_t(a.fw) * 4 - 1);
    if (!a.set_up) continue;
    const char* cr = reinterpret_cast<const char*>(a.rgb + 3 * std::ptrdiff_t(j) * a.image_width);
    for (std::ptrdiff_t o = 0; o < std::ptrdiff_t(a.fw) * 12; o += 64) __builtin_prefetch(cr + o);
    __builtin_prefetch(cr + std::ptrdiff_t(a.fw) * 12 - 1);
  }
  double rx = a.row[0], ry = a.row[1], rz = a.row[2];
  for (int j = 0; j < a.fh; ++j, rx += a.dv[0], ry += a.dv[1], rz += a.dv[2]) {
    double hx = rx, hy = ry, hz = rz;
    for (int i = 0; i < a.fw; ++i, hx += a.du[0], hy += a.du[1], hz += a.du[2]) {
      axx[i] = hx;
      axy[i] = hy;
      axz[i] = hz;
    }
    const float* zrow = a.z + std::ptrdiff_t(j) * a.image_width;
    const float* crow = a.rgb + 3 * std::ptrdiff_t(j) * a.image_width;
    for (int i = 0; i < a.fw; i += N) {
      const std::size_t k = std::size_t(j) * s + std::size_t(i);
      const float *zp = zrow + i, *cp = crow + 3 * i;
      if (i + N > a.fw) {  // the row's last vector: no read past the footprint
        for (int q = 0; q < N; ++q) zbuf[q] = i + q < a.fw ? zp[q] : 0.f;
        if (a.set_up)
          for (int q = 0; q < 3 * N; ++q) cbuf[q] = i + q / 3 < a.fw ? cp[q] : 0.f;
        zp = zbuf;
        cp = cbuf;
      }
      const VD z = hn::PromoteTo(dd, hn::LoadU(df, zp));
      const VD d = hn::IfThenZeroElse(hn::Le(z, zero), hn::Div(one, z));  // disparity_of: 1 / inf = 0, NaN stays
      const VD h_x = hn::Add(hn::LoadU(dd, axx + i), hn::Mul(d, bx));
      const VD h_y = hn::Add(hn::LoadU(dd, axy + i), hn::Mul(d, by));
      const VD h_z = hn::Add(hn::LoadU(dd, axz + i), hn::Mul(d, bz));
      const VD w = hn::Div(one, h_z);
      const VD x = hn::Mul(h_x, w), y = hn::Mul(h_y, w);
      hn::StoreU(d, dd, a.d + k);
      hn::StoreU(x, dd, a.x + k);
      hn::StoreU(y, dd, a.y + k);
      hn::StoreU(hn::DemoteTo(df, hn::Mul(d, w)), df, a.inv_z + k);
      store_mask(hn::Gt(h_z, hn::Mul(hither, d)), a.valid + k);
      if (!a.set_up) continue;
      const VD ax = hn::Abs(x), ay = hn::Abs(y);
      store_mask(hn::Gt(hn::IfThenElse(hn::Lt(ax, ay), ay, ax), far), a.far + k);
      hn::Vec<decltype(df)> c[3];
      hn::LoadInterleaved3(df, cp, c[0], c[1], c[2]);
      for (int ch = 0; ch < 3; ++ch) {
        const auto v = hn::Min(hn::Max(c[ch], hn::Zero(df)), hn::Set(df, 1.0f));
        const auto fixed = hn::Add(hn::Mul(hn::Add(hn::Mul(v, f255), fhalf), f8192), fhalf);
        hn::StoreU(hn::Sub(hn::ConvertTo(di, fixed), ione), di, a.channel[ch] + k);
      }
    }
  }

  if (a.footprint_only) return;  // samples, subsamples and nrec stay 0

  // The quad decision, a row of owned samples at a time.
  for (int i = 0; i < a.ni + N; ++i) a.own[i] = -std::int64_t(i < a.ni);  // a mask's rows are copied in below
  const VD max_edge = hn::Set(dd, a.max_edge), t = hn::Set(dd, a.max_step), eps = hn::Set(dd, 1e-6);
  const VD c255 = hn::Set(dd, 255.0), three = hn::Set(dd, 3.0), fw = hn::Set(dd, double(a.fw));
  auto smax = [](const VD& p, const VD& q) { return hn::IfThenElse(hn::Lt(p, q), q, p); };  // std::max
  auto connect = [&](const VD& lo, const VD& hi) { return hn::Le(hn::Sub(hi, lo), hn::Mul(t, hi)); };
  auto length = [&](std::size_t p, std::size_t q) {
    return smax(hn::Abs(hn::Sub(hn::LoadU(dd, a.x + p), hn::LoadU(dd, a.x + q))),
                hn::Abs(hn::Sub(hn::LoadU(dd, a.y + p), hn::LoadU(dd, a.y + q))));
  };
  auto factor = [&](const VD& len) {
    const VD v0 = hn::Sub(len, eps), v = hn::IfThenElse(hn::Lt(c255, v0), c255, v0);
    const VD i = hn::Trunc(v);
    return hn::Min(hn::Max(hn::Add(i, hn::IfThenElseZero(hn::Gt(v, i), one)), one), c255);
  };
  HWY_ALIGN std::int32_t lanes[4][16];
  VD subsamples = zero;
  std::int64_t samples = 0;
  std::size_t nrec = 0;
  for (int j = 0; j < a.nj; ++j) {
    if (a.mask)
      for (int i = 0; i < a.ni; ++i) a.own[i] = -std::int64_t(a.mask[std::ptrdiff_t(j) * a.mask_stride + i] != 0);
    const bool has_down = j + 1 < a.fh;
    for (int i = 0; i < a.ni; i += N) {
      const std::size_t k = std::size_t(j) * s + std::size_t(i);
      const MD live = hn::And(load_mask(a.own + i), load_mask(a.valid + k));
      if (hn::AllFalse(dd, live)) continue;
      samples += std::int64_t(hn::CountTrue(dd, live));
      const VI k00 = hn::Iota(di, std::int32_t(k));
      if (a.splat) {
        subsamples = hn::Add(subsamples, hn::IfThenElseZero(live, one));
        if (!a.set_up) continue;
        const unsigned m = mask_bits(hn::AndNot(load_mask(a.far + k), live));
        hn::StoreU(hn::Zero(di), di, a.qcode + nrec);
        hn::StoreU(ione, di, a.qnu + nrec);
        hn::StoreU(ione, di, a.qnv + nrec);
        hn::StoreU(hn::TableLookupLanes(k00, hn::SetTableIndices(di, simd::kCompress.lanes[m])), di, a.q00 + nrec);
        nrec += std::size_t(__builtin_popcount(m));
        continue;
      }
      const VD d00 = hn::LoadU(dd, a.d + k), d10 = hn::LoadU(dd, a.d + k + 1);
      const VD d01 = hn::LoadU(dd, a.d + k + s), d11 = hn::LoadU(dd, a.d + k + s + 1);
      const MD has_right = hn::Lt(hn::Iota(dd, double(i + 1)), fw);
      const VD top = length(k, k + 1), left = length(k, k + s);
      const MD right = hn::And(
          hn::And(hn::And(has_right, load_mask(a.valid + k + 1)), connect(hn::Min(d00, d10), hn::Max(d00, d10))),
          hn::Le(top, max_edge));
      MD down = hn::And(hn::And(load_mask(a.valid + k + s), connect(hn::Min(d00, d01), hn::Max(d00, d01))),
                        hn::Le(left, max_edge));
      if (!has_down) down = hn::Lt(one, zero);  // none
      const VD bottom = length(k + s, k + s + 1), rightside = length(k + 1, k + s + 1);
      const VD lo = hn::Min(hn::Min(d00, d10), hn::Min(d01, d11)), hi = hn::Max(hn::Max(d00, d10), hn::Max(d01, d11));
      const MD quad = hn::And(hn::And(hn::And(right, down), hn::And(load_mask(a.valid + k + s + 1), connect(lo, hi))),
                              hn::And(hn::Le(bottom, max_edge), hn::Le(rightside, max_edge)));
      const VD nu = hn::IfThenElse(hn::Or(quad, right), factor(hn::IfThenElse(quad, smax(top, bottom), top)), one);
      const VD nv = hn::IfThenElse(hn::Or(quad, down), factor(hn::IfThenElse(quad, smax(left, rightside), left)), one);
      subsamples = hn::Add(
          subsamples, hn::IfThenElseZero(live, hn::IfThenElse(quad, hn::Mul(nu, nv), hn::Sub(hn::Add(nu, nv), one))));
      if (!a.set_up) continue;
      // The first record (the quad, or the top edge or the sample alone), and the left edge below
      // an unconnected sample; neither when one of its corners is far.
      const MD far00 = load_mask(a.far + k), far10 = load_mask(a.far + k + 1);
      const MD far01 = load_mask(a.far + k + s), far11 = load_mask(a.far + k + s + 1);
      const MD far_first = hn::Or(hn::Or(far00, hn::And(right, far10)), hn::And(quad, hn::Or(far01, far11)));
      const MD first = hn::AndNot(far_first, live);
      const MD second = hn::AndNot(hn::Or(quad, hn::Or(far00, far01)), hn::And(live, down));
      const VI code = hn::DemoteTo(di, hn::IfThenElse(quad, three, hn::IfThenElseZero(right, one)));
      const VI nu_i = hn::DemoteTo(di, nu), nv_i = hn::DemoteTo(di, nv);
      const VI nv_first = hn::DemoteTo(di, hn::IfThenElse(quad, nv, one));
      if (hn::AllFalse(dd, second)) {
        const unsigned m = mask_bits(first);
        const auto perm = hn::SetTableIndices(di, simd::kCompress.lanes[m]);
        hn::StoreU(hn::TableLookupLanes(code, perm), di, a.qcode + nrec);
        hn::StoreU(hn::TableLookupLanes(nu_i, perm), di, a.qnu + nrec);
        hn::StoreU(hn::TableLookupLanes(nv_first, perm), di, a.qnv + nrec);
        hn::StoreU(hn::TableLookupLanes(k00, perm), di, a.q00 + nrec);
        nrec += std::size_t(__builtin_popcount(m));
        continue;
      }
      hn::Store(code, di, lanes[0]);
      hn::Store(nu_i, di, lanes[1]);
      hn::Store(nv_first, di, lanes[2]);
      hn::Store(nv_i, di, lanes[3]);
      const VI f = as_int(first), sc = as_int(second);
      HWY_ALIGN std::int32_t has[2][16];
      hn::Store(f, di, has[0]);
      hn::Store(sc, di, has[1]);
      for (int q = 0; q < N; ++q) {
        if (has[0][q]) {
          a.q00[nrec] = std::int32_t(k) + q;
          a.qcode[nrec] = lanes[0][q];
          a.qnu[nrec] = lanes[1][q];
          a.qnv[nrec] = lanes[2][q];
          ++nrec;
        }
        if (has[1][q]) {
          a.q00[nrec] = std::int32_t(k) + q;
          a.qcode[nrec] = soa::kDown | soa::kFirstRow;
          a.qnu[nrec] = 1;
          a.qnv[nrec] = lanes[3][q];
          ++nrec;
        }
      }
    }
  }
  a.samples = samples;
  a.subsamples = std::int64_t(hn::GetLane(hn::SumOfLanes(dd, subsamples)));
  a.nrec = nrec;
}

// The regions the owned samples land in (TileRasterizer::landed_regions' reference): a vector of
// samples skips at once when every live one is in the last region landed in (the collector's
// rectangle), else its live lanes go to the collector one by one, in the reference's order.
void LandedRegions(const LandedArrays& a, LandedRegionCollector& c) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int64_t, decltype(dd)> d64;
  const int N = int(hn::Lanes(dd));
  const std::size_t s = std::size_t(a.stride);
  auto load_mask = [&](const std::int64_t* p) { return hn::MaskFromVec(hn::BitCast(dd, hn::LoadU(d64, p))); };
  HWY_ALIGN double xs[8], ys[8];
  for (int i = 0; i < a.ni + N; ++i) a.own[i] = -std::int64_t(i < a.ni);
  for (int j = 0; j < a.nj; ++j) {
    if (a.mask)
      for (int i = 0; i < a.ni; ++i) a.own[i] = -std::int64_t(a.mask[std::ptrdiff_t(j) * a.mask_stride + i] != 0);
    for (int i = 0; i < a.ni; i += N) {
      const std::size_t k = std::size_t(j) * s + std::size_t(i);
      const auto live = hn::And(load_mask(a.own + i), load_mask(a.valid + k));
      const auto x = hn::LoadU(dd, a.x + k), y = hn::LoadU(dd, a.y + k);
      const auto inside = hn::And(hn::And(hn::Ge(x, hn::Set(dd, c.x0)), hn::Lt(x, hn::Set(dd, c.x1))),
                                  hn::And(hn::Ge(y, hn::Set(dd, c.y0)), hn::Lt(y, hn::Set(dd, c.y1))));
      if (hn::AllFalse(dd, hn::AndNot(inside, live))) continue;
      hn::Store(x, dd, xs);
      hn::Store(y, dd, ys);
      for (unsigned m = MaskBits(dd, live); m; m &= m - 1) {
        const int q = __builtin_ctz(m);
        c.add(xs[q], ys[q]);
      }
    }
  }
}

// The footprint's summaries for occlusion culling (TileRasterizer::footprint_edges_within and
// least_inv_z are their scalar references): whole vectors along a row, the row's tail masked off
// (the footprint's padding makes the loads past it safe). Comparisons and minima are exact, so the
// answers are the reference's whatever the order.
bool FootprintEdgesWithin(const double* x, const double* y, int fw, int fh, int stride, double limit) {
  const hn::ScalableTag<double> dd;
  const int N = int(hn::Lanes(dd));
  const auto lim = hn::Set(dd, limit);
  auto longer = hn::FirstN(dd, 0);
  // Edges from (a, b) to the corner `step` further on, for `count` corners of row b from a.
  auto edges = [&](const double* xr, const double* yr, int a, std::size_t step, int count) {
    const auto dx = hn::Sub(hn::LoadU(dd, xr + a + step), hn::LoadU(dd, xr + a));
    const auto dy = hn::Sub(hn::LoadU(dd, yr + a + step), hn::LoadU(dd, yr + a));
    const auto over = hn::Or(hn::Gt(hn::Abs(dx), lim), hn::Gt(hn::Abs(dy), lim));
    longer = hn::Or(longer, hn::And(hn::FirstN(dd, std::size_t(count)), over));
  };
  for (int b = 0; b < fh; ++b) {
    const double *xr = x + std::size_t(b) * stride, *yr = y + std::size_t(b) * stride;
    for (int a = 0; a + 1 < fw; a += N) edges(xr, yr, a, 1, fw - 1 - a);
    if (b + 1 == fh) break;
    for (int a = 0; a < fw; a += N) edges(xr, yr, a, std::size_t(stride), fw - a);
  }
  return hn::AllFalse(dd, longer);
}

float LeastInvZ(const float* inv_z, int stride, int a0, int b0, int a1, int b1) {
  const hn::ScalableTag<float> df;
  const int N = int(hn::Lanes(df));
  auto least = hn::Set(df, inv_z[std::size_t(b0) * stride + a0]);
  for (int b = b0; b <= b1; ++b) {
    const float* row = inv_z + std::size_t(b) * stride;
    for (int a = a0; a <= a1; a += N) {
      const auto v = hn::LoadU(df, row + a);
      least = hn::IfThenElse(hn::And(hn::FirstN(df, std::size_t(a1 + 1 - a)), hn::Lt(v, least)), v, least);
    }
  }
  return hn::GetLane(hn::MinOfLanes(df, least));
}

// The quad setup (TileRasterizer::set_up_records_reference, the scalar reference) of records
// [0, n), a record a lane: its corners gathered from the footprint; positions in doubles, two
// vectors of them a step, so that the 32-bit channels (16.16 positions, colour, 1/z) fill whole
// vectors. Each lane does the reference's operations in its order (std::min(a, b) is Min(b, a):
// the same operand wins at +0 against -0), so the fields are the reference's bit for bit. The
// queued arrays and the records hold whole vectors (capacity a multiple of 16, the queue's tail
// set to the first corner), so the last vector runs past n freely.
void SetUpRecords(const SetUpArrays& a, std::size_t cap, std::size_t n) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<std::int32_t, decltype(dd)> dh;  // the 32-bit lanes of one vector of doubles
  const hn::Rebind<float, decltype(dd)> dfh;
  // Two vectors of doubles a step (records in whole vectors of 32-bit lanes), one on HWY_SCALAR.
#if HWY_TARGET == HWY_SCALAR
  const decltype(dh) di;
  constexpr int kHalves = 1;
#else
  const hn::Twice<decltype(dh)> di;
  constexpr int kHalves = 2;
#endif
  const hn::RebindToFloat<decltype(di)> df;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  using VH = hn::Vec<decltype(dh)>;
  const std::size_t H = hn::Lanes(dd), N = hn::Lanes(di);
  const VD far2 = hn::Set(dd, 2.0 * double(1 << 24)), fix_bias = hn::Set(dd, double(1 << 26));
  const VD fix_scale = hn::Set(dd, 65536.0), half = hn::Set(dd, 0.5);
  const VH far2_i = hn::Set(dh, 2 << 24), fix_off = hn::Set(dh, (1 << 11) - (1 << 26));
  using T64 = hn::Rebind<std::int64_t, decltype(dd)>;
  const T64 d64;
  const VI izero = hn::Zero(di), ione = hn::Set(di, 1), stride = hn::Set(di, a.stride);
  const VI right_bit = hn::Set(di, soa::kRight), down_bit = hn::Set(di, soa::kDown),
           first_row_bit = hn::Set(di, soa::kFirstRow);
  const auto fone = hn::Set(df, 1.0f), density_bias = hn::Set(df, a.density_bias);
  // Half h of a vector of 32-bit lanes, and a vector from its halves.
  auto half_of = [&](const VI& v, int h) {
#if HWY_TARGET == HWY_SCALAR
    (void)h;
    return v;
#else
    return h == 0 ? hn::LowerHalf(dh, v) : hn::UpperHalf(dh, v);
#endif
  };
  auto whole = [&](const VH* v) {
#if HWY_TARGET == HWY_SCALAR
    return v[0];
#else
    return hn::Combine(di, v[1], v[0]);
#endif
  };
  for (std::size_t k = 0; k < n; k += N) {
    // Corner q's index into the footprint, from the queued c00 and code.
    const VI code = hn::LoadU(di, a.qcode + k), nu = hn::LoadU(di, a.qnu + k), nv = hn::LoadU(di, a.qnv + k);
    const VI c00 = hn::LoadU(di, a.q00 + k), c10 = hn::Add(c00, hn::And(code, right_bit));
    const VI dn = hn::IfThenElseZero(hn::Ne(hn::And(code, down_bit), izero), stride);
    const VI word[4] = {c00, c10, hn::Add(c00, dn), hn::Add(c10, dn)};
    const auto down = hn::Ne(hn::And(code, first_row_bit), izero);
    hn::StoreU(nu, di, a.ints + soa::kNu * cap + k);
    hn::StoreU(hn::Sub(nv, hn::IfThenElseZero(down, ione)), di, a.ints + soa::kNv * cap + k);
    // Positions, a vector of doubles at a time: the origin, the bounds, the corners in 16.16.
    VH fx[4][kHalves], fy[4][kHalves];
    for (int h = 0; h < kHalves; ++h) {
      const std::size_t kh = k + std::size_t(h) * H;
      hn::Vec<decltype(d64)> dbl[4];
      for (int q = 0; q < 4; ++q) dbl[q] = hn::PromoteTo(d64, half_of(word[q], h));
      auto gx = [&](int q) { return hn::GatherIndex(dd, a.x, dbl[q]); };
      auto gy = [&](int q) { return hn::GatherIndex(dd, a.y, dbl[q]); };
      const VD x00 = gx(0), y00 = gy(0), x10 = gx(1), y10 = gy(1), x01 = gx(2), y01 = gy(2), x11 = gx(3), y11 = gy(3);
      const VD x_lo = hn::Min(hn::Min(x11, x01), hn::Min(x10, x00)),
               x_hi = hn::Max(hn::Max(x11, x01), hn::Max(x10, x00));
      const VD y_lo = hn::Min(hn::Min(y11, y01), hn::Min(y10, y00)),
               y_hi = hn::Max(hn::Max(y11, y01), hn::Max(y10, y00));
      const VH ox = hn::Sub(hn::DemoteTo(dh, hn::Add(x00, far2)), far2_i);
      const VH oy = hn::Sub(hn::DemoteTo(dh, hn::Add(y00, far2)), far2_i);
      hn::StoreU(ox, dh, a.ints + soa::kOx * cap + kh);
      hn::StoreU(oy, dh, a.ints + soa::kOy * cap + kh);
      const VD oxd = hn::PromoteTo(dd, ox), oyd = hn::PromoteTo(dd, oy);
      hn::StoreU(hn::DemoteTo(dfh, hn::Sub(x_lo, oxd)), dfh, a.floats + soa::kXlo * cap + kh);
      hn::StoreU(hn::DemoteTo(dfh, hn::Sub(x_hi, oxd)), dfh, a.floats + soa::kXhi * cap + kh);
      hn::StoreU(hn::DemoteTo(dfh, hn::Sub(y_lo, oyd)), dfh, a.floats + soa::kYlo * cap + kh);
      hn::StoreU(hn::DemoteTo(dfh, hn::Sub(y_hi, oyd)), dfh, a.floats + soa::kYhi * cap + kh);
      auto fixed = [&](const VD& v, const VD& o) {
        return hn::Add(hn::DemoteTo(dh, hn::Add(hn::Add(hn::Mul(hn::Sub(v, o), fix_scale), half), fix_bias)), fix_off);
      };
      const VD xs[4] = {x00, x10, x01, x11}, ys[4] = {y00, y10, y01, y11};
      for (int q = 0; q < 4; ++q) {
        fx[q][h] = fixed(xs[q], oxd);
        fy[q][h] = fixed(ys[q], oyd);
      }
    }
    auto colour = [&](int q, int ch) { return hn::GatherIndex(di, a.channel[ch], word[q]); };
    // The z-test key's scale (params.hpp, density_bias) and the factors' reciprocals, from the tables.
    const auto bias =
        hn::Sub(fone, hn::Mul(density_bias, hn::Add(hn::GatherIndex(df, a.log2, nu), hn::GatherIndex(df, a.log2, nv))));
    const auto iu = hn::GatherIndex(df, a.recip, nu), iv = hn::GatherIndex(df, a.recip, nv), iuv = hn::Mul(iu, iv);
    auto qz = [&](int q) { return hn::Mul(hn::GatherIndex(df, a.inv_z, word[q]), bias); };
    const auto z00 = qz(0), z10 = qz(1), z01 = qz(2), z11 = qz(3);
    auto channel = [&](int ch, const VI& c00, const VI& c10, const VI& c01, const VI& c11) {
      const VI top = hn::Sub(c10, c00);
      const VI dl = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, hn::Sub(c01, c00)), iv));
      const VI step = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, top), iu));
      const VI dstep = hn::ConvertTo(di, hn::Mul(hn::ConvertTo(df, hn::Sub(hn::Sub(c11, c01), top)), iuv));
      hn::StoreU(hn::IfThenElse(down, hn::Add(c00, dl), c00), di, a.ints + std::size_t(soa::kStart + ch) * cap + k);
      hn::StoreU(dl, di, a.ints + std::size_t(soa::kDl + ch) * cap + k);
      hn::StoreU(hn::IfThenElse(down, hn::Add(step, dstep), step), di, a.ints + std::size_t(soa::kStep + ch) * cap + k);
      hn::StoreU(dstep, di, a.ints + std::size_t(soa::kDstep + ch) * cap + k);
    };
    channel(0, whole(fx[0]), whole(fx[1]), whole(fx[2]), whole(fx[3]));
    channel(1, whole(fy[0]), whole(fy[1]), whole(fy[2]), whole(fy[3]));
    channel(2, colour(0, 0), colour(1, 0), colour(2, 0), colour(3, 0));
    channel(3, colour(0, 1), colour(1, 1), colour(2, 1), colour(3, 1));
    channel(4, colour(0, 2), colour(1, 2), colour(2, 2), colour(3, 2));
    const auto fdown = hn::RebindMask(df, down);
    const auto dl_z = hn::Mul(hn::Sub(z01, z00), iv), step_z = hn::Mul(hn::Sub(z10, z00), iu);
    const auto dstep_z = hn::Mul(hn::Sub(hn::Sub(z11, z01), hn::Sub(z10, z00)), iuv);
    hn::StoreU(hn::IfThenElse(fdown, hn::Add(z00, dl_z), z00), df, a.floats + soa::kStartZ * cap + k);
    hn::StoreU(dl_z, df, a.floats + soa::kDlZ * cap + k);
    hn::StoreU(hn::IfThenElse(fdown, hn::Add(step_z, dstep_z), step_z), df, a.floats + soa::kStepZ * cap + k);
    hn::StoreU(dstep_z, df, a.floats + soa::kDstepZ * cap + k);
  }
}

}  // namespace we::ibrw::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // WE_IBRW_RASTER_SIMD_INL_H_
