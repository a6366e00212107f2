// Reconstruction of a region: offset-weighted tent (or the splat baseline's box), then hole filling.
#include "model/ibrw/reconstruct.hpp"

#include <algorithm>
#include <cmath>

namespace we::ibrw {

// Hole filling, pass by pass from the state before each pass, so the order does not matter.
void RegionReconstructor::fill_holes(int pw, int ph, std::int64_t left) {
  for (int pass = 0; pass < params_.hole_fill_passes && left > 0; ++pass) {
    next_ = color_;
    next_hole_ = hole_;
    for (int pj = 0; pj < ph; ++pj)
      for (int pi = 0; pi < pw; ++pi) {
        const std::size_t k = std::size_t(pj) * pw + pi;
        if (!hole_[k]) continue;
        glm::vec3 sum(0.f);
        int m = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int qi = pi + di, qj = pj + dj;
            if ((di == 0 && dj == 0) || qi < 0 || qj < 0 || qi >= pw || qj >= ph) continue;
            const std::size_t q = std::size_t(qj) * pw + qi;
            if (hole_[q]) continue;
            sum += color_[q];
            ++m;
          }
        if (m) {
          next_[k] = sum / float(m);
          next_hole_[k] = 0;
          --left;
        }
      }
    color_.swap(next_);
    hole_.swap(next_hole_);
  }
}

ReconstructCounts RegionReconstructor::reconstruct(const Warpbuffer& wb, const RegionLayout& layout, int rx, int ry,
                                                   Image& out, std::vector<std::uint8_t>* holes) {
  ReconstructCounts counts;
  const WarpbufferBox core = layout.core(rx, ry);
  const int s = layout.supersampling;
  const int px0 = core.x0 / s, py0 = core.y0 / s, pw = (core.x1 - core.x0) / s, ph = (core.y1 - core.y0) / s;
  const std::size_t n = std::size_t(pw) * std::size_t(ph);
  color_.assign(n, glm::vec3(0.f));
  hole_.assign(n, 0);
  for (int ly = core.y0 - wb.y0(); ly < core.y1 - wb.y0(); ++ly)
    for (int lx = core.x0 - wb.x0(); lx < core.x1 - wb.x0(); ++lx) counts.empty_locations += wb.empty_at(lx, ly);

  const double radius = params_.filter_radius_locations;
  const bool splat = params_.reconstruction == Reconstruction::splat;
  for (int pj = 0; pj < ph; ++pj)
    for (int pi = 0; pi < pw; ++pi) {
      const std::size_t k = std::size_t(pj) * pw + pi;
      glm::vec3 sum(0.f);
      float wsum = 0;
      if (splat) {
        const int lx0 = (px0 + pi) * s - wb.x0(), ly0 = (py0 + pj) * s - wb.y0();
        for (int ly = ly0; ly < ly0 + s; ++ly)
          for (int lx = lx0; lx < lx0 + s; ++lx)
            if (!wb.empty_at(lx, ly)) {
              sum += SubsamplePayload::color(wb.payload(lx, ly));
              wsum += 1;
            }
      } else {
        // Pixel centre relative to the warpbuffer's origin, and the locations the tent reaches.
        const double cx = (px0 + pi + 0.5) * s - wb.x0(), cy = (py0 + pj + 0.5) * s - wb.y0();
        const int lx_lo = std::max(0, int(std::floor(cx - radius))),
                  lx_hi = std::min(wb.width() - 1, int(std::ceil(cx + radius)) - 1);
        const int ly_lo = std::max(0, int(std::floor(cy - radius))),
                  ly_hi = std::min(wb.height() - 1, int(std::ceil(cy + radius)) - 1);
        const float inv_r = float(1.0 / radius), fcx = float(cx), fcy = float(cy);
        for (int ly = ly_lo; ly <= ly_hi; ++ly)
          for (int lx = lx_lo; lx <= lx_hi; ++lx) {
            if (wb.empty_at(lx, ly)) continue;
            const std::uint32_t p = wb.payload(lx, ly);
            const float wx = 1.0f - std::fabs(float(lx) + SubsamplePayload::offset_x(p) - fcx) * inv_r;
            const float wy = 1.0f - std::fabs(float(ly) + SubsamplePayload::offset_y(p) - fcy) * inv_r;
            if (wx <= 0 || wy <= 0) continue;
            sum += (wx * wy) * SubsamplePayload::color(p);
            wsum += wx * wy;
          }
      }
      if (wsum > 0)
        color_[k] = sum / wsum;
      else
        hole_[k] = 1;
    }
  for (auto h : hole_) counts.hole_pixels += h;
  counts.pixels = std::int64_t(n);
  if (holes)
    for (int pj = 0; pj < ph; ++pj)
      for (int pi = 0; pi < pw; ++pi)
        (*holes)[std::size_t(py0 + pj) * out.width + px0 + pi] = hole_[std::size_t(pj) * pw + pi];

  fill_holes(pw, ph, counts.hole_pixels);
  for (int pj = 0; pj < ph; ++pj)
    for (int pi = 0; pi < pw; ++pi) out.at(px0 + pi, py0 + pj) = color_[std::size_t(pj) * pw + pi];
  return counts;
}

}  // namespace we::ibrw
