// Naming a frame's bottleneck, the same way at every fidelity: what its critical path waited on.
#include "model/engine/engine_stats.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

namespace we::model {

void name_bottleneck(FrameStats& st) {
  st.critical_node = -1;
  st.bottleneck = "none";
  for (std::size_t i = 0; i < st.nodes.size(); ++i)
    if (st.nodes[i].regions > 0 && (st.critical_node < 0 || st.nodes[i].finish_s > st.nodes[static_cast<std::size_t>(st.critical_node)].finish_s))
      st.critical_node = static_cast<int>(i);
  if (st.critical_node < 0) return;
  const auto& nd = st.nodes[static_cast<std::size_t>(st.critical_node)];
  const std::string node = fmt::format("node_{}", st.critical_node);
  // After its last hand-over the frame waits for that region's filtering and pixels.
  const double tail = std::max(0.0, st.frame_time_s - nd.finish_s);
  const std::pair<double, std::string> causes[] = {
      {nd.warp_s, node + ".warp_array"},
      {nd.stall_host_s, "host_tiles"},
      {nd.stall_peer_s, "peer_tiles"},
      {nd.stall_cache_s, node + ".tile_cache"},
      {nd.stall_bank_s, node + ".region_accumulator"},
      {nd.stall_buffer_s + tail, node + ".reconstruction_buffer"},
  };
  double worst = 0;
  for (const auto& [seconds, name] : causes)
    if (seconds > worst) worst = seconds, st.bottleneck = name;
}

}  // namespace we::model
