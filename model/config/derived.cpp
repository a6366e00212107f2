// Figures derived from several keys.
#include "model/config/derived.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "model/config/quoting.hpp"

namespace we::config {

double tile_bytes(const Config& cfg) {
  const auto side = static_cast<double>(cfg.integer("tile.size") + cfg.integer("tile.apron"));
  return side * side * cfg.real("tile.sample_bytes");
}

std::uint64_t tile_cache_tiles(const Config& cfg) {
  return static_cast<std::uint64_t>(static_cast<double>(cfg.integer("tile_cache.chips")) *
                                    cfg.real("tile_cache.capacity") / tile_bytes(cfg));
}

double tile_cache_tile_bandwidth(const Config& cfg) {
  return static_cast<double>(cfg.integer("tile_cache.chips")) * cfg.real("tile_cache.bandwidth") *
         (1.0 - cfg.real("tile_cache.instruction_share"));
}

std::optional<std::array<double, 4>> output_intrinsics(const Config& cfg) {
  const std::string& text = cfg.text("output.intrinsics");
  if (text == "fov") return std::nullopt;
  std::string spaced = text;
  for (char& c : spaced)
    if (c == ',') c = ' ';
  std::istringstream in(spaced);
  std::array<double, 4> k{};
  std::string extra;
  bool ok = true;
  for (double& v : k) ok = ok && (in >> v) && std::isfinite(v);
  if (!ok || (in >> extra) || !(k[0] > 0) || !(k[1] > 0)) {
    const std::string& src = cfg.source("output.intrinsics");
    throw ConfigError(
        fmt::format("{}: output.intrinsics: {} is not four numbers with positive focal lengths; expected "
                    "'fx fy cx cy' in pixels, or fov",
                    src == "--set" ? std::string("--set") : src, quoted(text)));
  }
  if (cfg.choice("output.convention") == "opencv") k[2] += 0.5, k[3] += 0.5;
  return k;
}

}  // namespace we::config
