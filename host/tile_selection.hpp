// Tile selection (paper 2.3, 3): which tiles or tile segments of the cell's reference images the
// engine renders for one desired view, as a policy chosen by host.mode.
//   vfc    every tile whose conservative box meets the screen (view-frustum culling);
//   vfcts  the same on tile segments (a tile spanning several surfaces is split by depth);
//   oc     vfcts, then occlusion culling: segments approximated by quads rendered front to back
//          into a low-resolution depth buffer of the desired view, a segment culled when every
//          location of its box is already covered by something nearer than its nearest point; then
//          coincident-tile arbitration: where the same surface is in several reference images,
//          the segment whose sampling rate is closest to the desired image's (one sample a
//          pixel) is kept and the others culled.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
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
  const ibrw::DepthImage* ref = nullptr;
  const ibrw::WarpTransform* warp = nullptr;  // reference to desired warpbuffer locations
  ibrw::TileCoord tile;
  const std::uint8_t* mask = nullptr;         // segment samples (null: the whole tile)
  int samples = 0;
  ibrw::TileFrustum frustum;
  ibrw::WarpbufferBox box;                    // non-empty
};

class TileSelector {
 public:
  virtual ~TileSelector() = default;
  virtual const char* name() const = 0;
  // Whether the candidates are tile segments (else whole tiles).
  virtual bool segments() const = 0;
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

// The occlusion-culling depth buffer of the desired view: which warpbuffer locations something
// covers (their centres, as the warpbuffer samples), and, at low resolution (cells of `cell` x
// `cell` locations), the farthest depth of whatever covers locations of the cell. A box is hidden
// behind depth z when every location in it is covered and every cell it meets is below z: no
// surface rendered from then on in the box can show unless nearer than z.
class OcclusionBuffer {
 public:
  OcclusionBuffer(int width, int height, int cell);
  void clear();
  // Covers the location centres the closed polygon (warpbuffer locations, nonzero winding) encloses,
  // at depth `depth` (the farthest of the polygon's surface).
  void fill(const std::vector<double>& xs, const std::vector<double>& ys, double depth);
  // True when every location of the box is covered and every cell it meets is below `limit`.
  bool hidden(const ibrw::WarpbufferBox& box, double limit) const;
  bool covered(int x, int y) const {
    return (bits_[static_cast<std::size_t>(y) * words_ + static_cast<std::size_t>(x >> 6)] >> (x & 63)) & 1u;
  }
  double depth(int x, int y) const { return depth_[static_cast<std::size_t>(y / cell_) * cols_ + x / cell_]; }

 private:
  int width_, height_, cell_, cols_, rows_;
  std::size_t words_;
  std::vector<std::uint64_t> bits_;  // a row of words_ words a location row
  std::vector<double> depth_;        // a cell's farthest covering depth (0: nothing)
};

}  // namespace we::host
