// Tile selection (paper 2.3, 3): which tiles or tile segments of the cell's reference images the
// engine renders for one desired view, as a policy chosen by host.mode.
//   vfc    every tile whose conservative box meets the screen (view-frustum culling);
//   vfcts  the same on tile segments (a tile spanning several surfaces is split by depth);
//   oc     vfcts, then occlusion culling: segments approximated by quads rendered front to back
//          into a low-resolution depth buffer of the desired view, a segment culled when every
//          buffer sample in its box is already covered by something nearer than its nearest point; then
//          coincident-tile arbitration: where the same surface is in several reference images,
//          the segment whose sampling rate is closest to the desired image's (one sample a
//          pixel) is kept and the others culled.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/config/config.hpp"
#include "model/ibrw/box.hpp"
#include "model/ibrw/image.hpp"
#include "model/ibrw/params.hpp"
#include "model/ibrw/tile.hpp"
#include "model/ibrw/warp.hpp"

namespace we::host {

// A tile or segment whose box meets the screen: what a selector chooses among.
struct Candidate {
  const ibrw::DepthImage* ref = nullptr;      // null when neither the selector nor the detail reads pixels
  const ibrw::WarpTransform* warp = nullptr;  // reference to desired warpbuffer locations
  ibrw::TileCoord tile;
  const std::uint8_t* mask = nullptr;  // segment samples (null: the whole tile)
  int samples = 0;
  ibrw::TileFrustum frustum;
  ibrw::WarpbufferBox box;  // non-empty
  // Whether the tile's footprint is one surface in its reference image, which no view changes: a
  // selector's memo for the cell (0 not yet known, 1 one, 2 not; null: none kept).
  std::uint8_t* one_surface = nullptr;
};

class TileSelector {
 public:
  virtual ~TileSelector() = default;
  virtual const char* name() const = 0;
  // Whether the candidates are tile segments (else whole tiles).
  virtual bool segments() const = 0;
  // Whether select() reads the candidates' pixels (Candidate::ref); else ref may be null.
  virtual bool reads_pixels() const = 0;
  // The indices of the candidates the frame renders, ascending. `width` x `height` are the desired
  // image's warpbuffer locations.
  virtual std::vector<std::size_t> select(const std::vector<Candidate>& candidates, int width, int height) = 0;
};

// vfc | vfcts | oc; throws std::invalid_argument for another name.
std::unique_ptr<TileSelector> make_tile_selector(const std::string& mode, const config::Config& cfg,
                                                 const ibrw::KernelParams& kp);

// The nearest desired view-axis depth any point of the frustum can have under `w` (-inf when some
// point is at or behind the desired camera's plane, +inf for sky alone): the bound occlusion
// culling compares with.
double nearest_depth(const ibrw::TileFrustum& f, const ibrw::WarpTransform& w);

// The occlusion-culling depth buffer of the desired view, at low resolution: one sample at the
// centre of every `cell` x `cell` block of warpbuffer locations, holding the least farthest depth
// of the occluders that cover it (+inf: none). A box is hidden behind depth z when every sample of
// the blocks it meets is below z: nothing in it can show unless nearer than z (at the samples).
class OcclusionBuffer {
 public:
  // Samples [begin, end) of the buffer in row-major order (within one row), and the depth they took.
  struct Span {
    std::uint32_t begin, end;
    double depth;
  };
  OcclusionBuffer(int width, int height, int cell);
  void clear();
  // The samples the closed polygon of `n` points (warpbuffer locations, nonzero winding) encloses
  // take min(sample, depth), `depth` being the farthest of the polygon's surface; the spans they
  // form are appended to `spans`, so that the same polygon can fill a cleared buffer again without
  // being scanned again.
  void fill(const double* xs, const double* ys, std::size_t n, double depth, std::vector<Span>& spans);
  void fill(const std::vector<double>& xs, const std::vector<double>& ys, double depth) {
    std::vector<Span> spans;
    fill(xs.data(), ys.data(), std::min(xs.size(), ys.size()), depth, spans);
  }
  // Spans a fill recorded take min(sample, their depth) again.
  void fill(const Span* begin, const Span* end);
  bool hidden(const ibrw::WarpbufferBox& box, double limit) const;
  int columns() const { return cols_; }
  int rows() const { return rows_; }
  double at(int c, int r) const { return depth_[static_cast<std::size_t>(r) * cols_ + c]; }

 private:
  int cell_, cols_, rows_;
  std::vector<double> depth_;
  std::vector<std::pair<double, int>> crossings_;  // fill's scratch: a scanline's edge crossings
};

}  // namespace we::host
