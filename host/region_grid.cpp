// Region grid geometry and binning.
#include "host/region_grid.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace we::host {

RegionGrid::RegionGrid(int width, int height, int region_w, int region_h)
    : width_(width), height_(height), region_w_(region_w), region_h_(region_h) {
  if (width <= 0 || height <= 0 || region_w <= 0 || region_h <= 0)
    throw std::invalid_argument(fmt::format("region grid {}x{} in {}x{} regions", width, height, region_w, region_h));
  cols_ = (width + region_w - 1) / region_w;
  rows_ = (height + region_h - 1) / region_h;
}

RegionGrid RegionGrid::from_config(const config::Config& cfg) {
  const auto res = cfg.resolution("output.resolution");
  const int ss = static_cast<int>(cfg.integer("warpbuffer.supersampling"));
  return RegionGrid(res.width * ss, res.height * ss, static_cast<int>(cfg.integer("region.width")) * ss,
                    static_cast<int>(cfg.integer("region.height")) * ss);
}

RegionRect RegionGrid::rect(contract::RegionId r) const {
  const int c = r.value % cols_, row = r.value / cols_;
  return {c * region_w_, row * region_h_, std::min(width_, (c + 1) * region_w_),
          std::min(height_, (row + 1) * region_h_)};
}

double Bins::overlap_factor() const {
  return distinct_tiles == 0 ? 1.0 : static_cast<double>(binned_tiles) / static_cast<double>(distinct_tiles);
}

Bins bin_tiles(const RegionGrid& grid, const std::vector<ScreenBox>& boxes) {
  Bins bins;
  bins.tiles.resize(static_cast<std::size_t>(grid.regions()));
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    std::size_t hits = 0;
    grid.for_each_overlapped(boxes[i], [&](contract::RegionId r) {
      bins.tiles[static_cast<std::size_t>(r.value)].push_back(i);
      ++hits;
    });
    bins.binned_tiles += hits;
    bins.distinct_tiles += hits > 0;
  }
  return bins;
}

}  // namespace we::host
