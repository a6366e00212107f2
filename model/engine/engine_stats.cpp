// Naming a frame's bottleneck, the same way at every fidelity.
#include "model/engine/engine_stats.hpp"

#include <fmt/format.h>

namespace we::model {

void name_bottleneck(FrameStats& st) {
  double worst = st.agp_busy_s;
  st.bottleneck = "agp";
  if (st.ring_busiest_link_s > worst) worst = st.ring_busiest_link_s, st.bottleneck = "ring";
  for (std::size_t i = 0; i < st.nodes.size(); ++i) {
    const auto& nd = st.nodes[i];
    if (nd.warp_s > worst) worst = nd.warp_s, st.bottleneck = fmt::format("node_{}.warp_array", i);
    if (nd.tile_cache_busy_s > worst) worst = nd.tile_cache_busy_s, st.bottleneck = fmt::format("node_{}.tile_cache", i);
    if (nd.reconstruction_busy_s > worst)
      worst = nd.reconstruction_busy_s, st.bottleneck = fmt::format("node_{}.reconstruction_buffer", i);
    if (nd.sample_processor_busy_s > worst)
      worst = nd.sample_processor_busy_s, st.bottleneck = fmt::format("node_{}.region_accumulator", i);
  }
  if (worst == 0) st.bottleneck = "none";
}

}  // namespace we::model
