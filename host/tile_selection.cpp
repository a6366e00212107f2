// The selection policies: view-frustum culling of tiles or segments, and occlusion culling with
// coincident-tile arbitration on top of the segments.
#include "host/tile_selection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "model/ibrw/raster.hpp"

namespace we::host {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// vfc and vfcts: every candidate (its box meets the screen).
class FrustumCulling final : public TileSelector {
 public:
  explicit FrustumCulling(bool segments) : segments_(segments) {}
  const char* name() const override { return segments_ ? "vfcts" : "vfc"; }
  bool segments() const override { return segments_; }
  bool reads_pixels() const override { return false; }
  std::vector<std::size_t> select(const std::vector<Candidate>& candidates, int, int) override {
    std::vector<std::size_t> all(candidates.size());
    std::iota(all.begin(), all.end(), 0);
    return all;
  }

 private:
  bool segments_;
};

// The candidates as occluders: each one's warped footprint as quads of kQuad x kQuad samples
// (outline and farthest depth of each), and how far its sampling rate is from one sample a desired
// pixel. Flat arrays kept from frame to frame: a frame has hundreds of thousands of candidates, and
// a few vectors each made allocation a third of oc's time.
constexpr int kQuad = 4;

struct Occluders {
  struct Quad {
    std::uint32_t begin, size;  // its outline: xs, ys [begin, begin + size)
    double far;
  };
  struct Entry {
    std::uint32_t quad_begin, quad_end;
    std::size_t span_begin, span_end;  // the buffer spans its first fill recorded
    double badness;                    // |ln(desired pixels a reference sample)|; +inf when not an occluder
  };
  std::vector<double> xs, ys;
  std::vector<Quad> quads;
  std::vector<Entry> entries;
  std::vector<OcclusionBuffer::Span> spans;
  std::vector<double> disparity_rows;  // one_surface's scratch: two footprint rows' disparities

  void clear() {
    xs.clear();
    ys.clear();
    quads.clear();
    entries.clear();
    spans.clear();
  }
  // The first fill scans the quads' outlines; a fill of a cleared buffer replays the spans it found.
  void fill(OcclusionBuffer& buffer, std::size_t k) {
    Entry& e = entries[k];
    e.span_begin = spans.size();
    for (std::uint32_t q = e.quad_begin; q < e.quad_end; ++q)
      buffer.fill(&xs[quads[q].begin], &ys[quads[q].begin], quads[q].size, quads[q].far, spans);
    e.span_end = spans.size();
  }
  void fill_again(OcclusionBuffer& buffer, std::size_t k) const {
    buffer.fill(spans.data() + entries[k].span_begin, spans.data() + entries[k].span_end);
  }
};

// Whether every quad of the tile's fw x fh footprint connects in its reference image: one surface,
// which no view changes, so the tile's memo keeps it for the cell.
bool one_surface(const Candidate& c, int fw, int fh, const ibrw::KernelParams& kp, std::vector<double>& rows) {
  if (c.one_surface && *c.one_surface) return *c.one_surface == 1;
  rows.resize(2 * static_cast<std::size_t>(fw));
  double *above = rows.data(), *below = above + fw;
  auto disparities = [&](int b, double* d) {
    for (int a = 0; a < fw; ++a) d[a] = ibrw::disparity_of(c.ref->z(c.tile.i0 + a, c.tile.j0 + b));
  };
  bool one = true;
  disparities(0, above);
  for (int b = 0; one && b + 1 < fh; ++b, std::swap(above, below)) {
    disparities(b + 1, below);
    for (int a = 0; one && a + 1 < fw; ++a)
      one = ibrw::disparities_connect(above[a], above[a + 1], below[a], below[a + 1], kp.max_disparity_step);
  }
  if (c.one_surface) *c.one_surface = one ? 1 : 2;
  return one;
}

// Appends the candidate warped to `out`; an occluder only when it is a whole tile that the rasterizer
// draws as one closed sheet: every footprint sample in front and not sky, every quad connected and
// no warped edge longer than max_edge_locations (so no quad falls apart into edges and points).
void add_occluder(const Candidate& c, ibrw::TileRasterizer& raster, const ibrw::KernelParams& kp, Occluders& out) {
  const auto first_quad = static_cast<std::uint32_t>(out.quads.size());
  out.entries.push_back({first_quad, first_quad, 0, 0, kInf});
  const ibrw::DepthImage& ref = *c.ref;
  const int ni = std::min(c.tile.size, ref.width() - c.tile.i0), nj = std::min(c.tile.size, ref.height() - c.tile.j0);
  if (c.samples < ni * nj) return;  // a part of a tile spanning several surfaces
  const int fw = ibrw::TileRasterizer::footprint_extent(c.tile.size, ref.width(), c.tile.i0);
  const int fh = ibrw::TileRasterizer::footprint_extent(c.tile.size, ref.height(), c.tile.j0);
  if (fw < 2 || fh < 2 || !one_surface(c, fw, fh, kp, out.disparity_rows)) return;
  raster.footprint(ref, c.tile, *c.warp);
  if (!raster.footprint_in_front() || !raster.footprint_edges_within(kp.max_edge_locations)) return;
  // Each quad's outline, clockwise in the image (top row, right column, bottom row, left column);
  // quads share their edges, so together they leave no crack.
  double area = 0;
  for (int qb = 0; qb + 1 < fh; qb += kQuad)
    for (int qa = 0; qa + 1 < fw; qa += kQuad) {
      const int a1 = std::min(qa + kQuad, fw - 1), b1 = std::min(qb + kQuad, fh - 1);
      const std::size_t begin = out.xs.size();
      auto push = [&](int a, int b) {
        const auto& k = raster.corner(a, b);
        out.xs.push_back(k.x);
        out.ys.push_back(k.y);
      };
      for (int a = qa; a <= a1; ++a) push(a, qb);
      for (int b = qb + 1; b <= b1; ++b) push(a1, b);
      for (int a = a1 - 1; a >= qa; --a) push(a, b1);
      for (int b = b1 - 1; b > qb; --b) push(qa, b);
      // Its farthest corner, inner ones included (1/x falls as x rises, rounded too).
      const double far = 1.0 / static_cast<double>(raster.least_inv_z(qa, qb, a1, b1));
      const std::size_t n = out.xs.size() - begin;
      const double *qx = &out.xs[begin], *qy = &out.ys[begin];
      for (std::size_t k = 0; k + 1 < n; ++k) area += qx[k] * qy[k + 1] - qx[k + 1] * qy[k];
      area += qx[n - 1] * qy[0] - qx[0] * qy[n - 1];  // the closing edge, last as before
      // 1/z is single precision: never nearer than the surface.
      out.quads.push_back({static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(n), far * (1 + 1e-6)});
    }
  const double s = c.warp->scale;
  const double pixels_a_sample = std::abs(0.5 * area) / (s * s) / (double(fw - 1) * (fh - 1));
  out.entries.back().quad_end = static_cast<std::uint32_t>(out.quads.size());
  out.entries.back().badness = pixels_a_sample > 0 ? std::abs(std::log(pixels_a_sample)) : kInf;
}

class OcclusionCulling final : public TileSelector {
 public:
  OcclusionCulling(const ibrw::KernelParams& kp, int divisor, double coincidence)
      : kp_(kp), divisor_(divisor), coincidence_(coincidence), raster_(kp) {}
  const char* name() const override { return "oc"; }
  bool segments() const override { return true; }
  bool reads_pixels() const override { return true; }

  std::vector<std::size_t> select(const std::vector<Candidate>& cands, int width, int height) override {
    const std::size_t n = cands.size();
    std::vector<double> nearest(n);
    for (std::size_t i = 0; i < n; ++i) nearest[i] = nearest_depth(cands[i].frustum, *cands[i].warp);
    OcclusionBuffer buffer(width, height, divisor_ * kp_.supersampling);

    // 1. Front to back by nearest point: culled when hidden; kept ones occlude what follows.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return nearest[a] < nearest[b]; });
    std::vector<std::size_t> kept;
    occluders_.clear();
    for (std::size_t i : order) {
      if (buffer.hidden(cands[i].box, nearest[i])) continue;
      add_occluder(cands[i], raster_, kp_, occluders_);
      occluders_.fill(buffer, kept.size());
      kept.push_back(i);
    }

    // 2. Coincident tiles: best sampled first; a candidate whose box is covered by what is already
    // kept at its own depth (within the tolerance) shows the same surface again, and goes.
    std::vector<std::size_t> by_rate(kept.size());
    std::iota(by_rate.begin(), by_rate.end(), 0);
    std::stable_sort(by_rate.begin(), by_rate.end(), [&](std::size_t a, std::size_t b) {
      return occluders_.entries[a].badness < occluders_.entries[b].badness;
    });
    buffer.clear();
    std::vector<std::size_t> out;
    for (std::size_t k : by_rate) {
      const std::size_t i = kept[k];
      const double limit = std::isfinite(nearest[i]) ? nearest[i] + coincidence_ * std::abs(nearest[i]) : nearest[i];
      if (buffer.hidden(cands[i].box, limit)) continue;
      occluders_.fill_again(buffer, k);
      out.push_back(i);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  ibrw::KernelParams kp_;
  int divisor_;
  double coincidence_;
  ibrw::TileRasterizer raster_;
  Occluders occluders_;  // this frame's, their storage kept for the next
};

}  // namespace

double nearest_depth(const ibrw::TileFrustum& f, const ibrw::WarpTransform& w) {
  // Depth is h.z / d = c(u, v) / d + b.z, c affine in (u, v): for each d its extremes are at the
  // rectangle's corners, and for each corner it is monotonic in d, so the minimum is at a corner
  // of the frustum's box.
  double best = kInf;
  for (double u : {f.u0, f.u1})
    for (double v : {f.v0, f.v1}) {
      const double c = w.A[0][2] * u + w.A[1][2] * v + w.A[2][2];
      if (f.d_min <= 0 && c <= 0) return -kInf;  // a point at infinity at or behind the camera's plane
      if (f.d_max > 0) best = std::min(best, c / f.d_max + w.b.z);
      if (f.d_min > 0) best = std::min(best, c / f.d_min + w.b.z);
    }
  return best;
}

OcclusionBuffer::OcclusionBuffer(int width, int height, int cell)
    : cell_(cell),
      cols_((width + cell - 1) / cell),
      rows_((height + cell - 1) / cell),
      depth_(static_cast<std::size_t>(cols_) * rows_, kInf) {}

void OcclusionBuffer::clear() { std::fill(depth_.begin(), depth_.end(), kInf); }

void OcclusionBuffer::fill(const double* xs, const double* ys, std::size_t n, double depth, std::vector<Span>& spans) {
  if (n < 3) return;
  const double s = cell_;
  const auto [ylo, yhi] = std::minmax_element(ys, ys + n);
  const int r0 = std::max(0, static_cast<int>(std::ceil(*ylo / s - 0.5)));
  const int r1 = std::min(rows_ - 1, static_cast<int>(std::floor(*yhi / s - 0.5)));
  std::vector<std::pair<double, int>>& crossings = crossings_;
  for (int r = r0; r <= r1; ++r) {
    // Scanline through row r's samples: the edges it crosses (half-open in y), in x.
    const double py = (r + 0.5) * s;
    crossings.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t l = k + 1 < n ? k + 1 : 0;
      if ((ys[k] <= py) == (ys[l] <= py)) continue;
      crossings.emplace_back(xs[k] + (py - ys[k]) * (xs[l] - xs[k]) / (ys[l] - ys[k]), ys[l] > ys[k] ? 1 : -1);
    }
    std::sort(crossings.begin(), crossings.end());
    int winding = 0;
    double* row = &depth_[static_cast<std::size_t>(r) * cols_];
    for (std::size_t k = 0; k + 1 < crossings.size(); ++k) {
      winding += crossings[k].second;
      if (winding == 0) continue;
      // Samples whose centre (c + 0.5) s is in [xa, xb).
      const int ca = std::max(0, static_cast<int>(std::ceil(crossings[k].first / s - 0.5)));
      const int cb = std::min(cols_, static_cast<int>(std::ceil(crossings[k + 1].first / s - 0.5)));
      if (ca >= cb) continue;
      for (int c = ca; c < cb; ++c) row[c] = std::min(row[c], depth);
      const auto first = static_cast<std::uint32_t>(r * cols_);
      spans.push_back({first + ca, first + cb, depth});
    }
  }
}

void OcclusionBuffer::fill(const Span* begin, const Span* end) {
  for (const Span* s = begin; s != end; ++s)
    for (std::uint32_t c = s->begin; c < s->end; ++c) depth_[c] = std::min(depth_[c], s->depth);
}

bool OcclusionBuffer::hidden(const ibrw::WarpbufferBox& box, double limit) const {
  if (box.empty()) return true;
  const int c0 = std::max(0, box.x0 / cell_), c1 = std::min(cols_ - 1, (box.x1 - 1) / cell_);
  const int r0 = std::max(0, box.y0 / cell_), r1 = std::min(rows_ - 1, (box.y1 - 1) / cell_);
  for (int r = r0; r <= r1; ++r)
    for (int c = c0; c <= c1; ++c)
      if (!(depth_[static_cast<std::size_t>(r) * cols_ + c] < limit)) return false;
  return true;
}

std::unique_ptr<TileSelector> make_tile_selector(const std::string& mode, const config::Config& cfg,
                                                 const ibrw::KernelParams& kp) {
  if (mode == "vfc") return std::make_unique<FrustumCulling>(false);
  if (mode == "vfcts") return std::make_unique<FrustumCulling>(true);
  if (mode == "oc")
    return std::make_unique<OcclusionCulling>(kp, static_cast<int>(cfg.integer("host.oc_divisor")),
                                              cfg.real("host.oc_coincidence"));
  throw std::invalid_argument(fmt::format("host.mode: '{}' is not a selection mode", mode));
}

}  // namespace we::host
