// The engine's parameters from the config, once.
#include "model/engine/engine_params.hpp"

#include "model/config/derived.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

namespace {
sc_core::sc_time seconds(double s) { return kernel_time(s); }

Fidelity fidelity_of(const std::string& name) {
  if (name == "analytic") return Fidelity::analytic;
  return name == "at" ? Fidelity::at : Fidelity::lt;  // validated: analytic, lt or at (auto is resolved before)
}
}  // namespace

EngineParams EngineParams::from(const config::Config& cfg) {
  EngineParams p;
  p.nodes = static_cast<int>(cfg.integer("nodes"));
  p.fidelity = fidelity_of(cfg.choice("sim.fidelity"));
  p.quantum = seconds(cfg.real("sim.quantum"));
  p.trace_level = cfg.choice("sim.trace_level") == "tiles" ? TraceLevel::tiles : TraceLevel::regions;
  const auto side = static_cast<std::uint64_t>(cfg.integer("tile.size"));
  p.tile_samples = side * side;
  p.tile_bytes = static_cast<std::uint64_t>(config::tile_bytes(cfg));
  p.region_pixels = static_cast<std::uint64_t>(cfg.integer("region.width") * cfg.integer("region.height"));
  p.clock_hz = cfg.real("warp_array.clock");
  p.warp_cycles = static_cast<std::uint64_t>(cfg.integer("warp_array.warp_cycles"));
  p.output_cycles = static_cast<std::uint64_t>(cfg.integer("warp_array.output_cycles"));
  p.sample_processors = static_cast<int>(cfg.integer("region_accumulator.sample_processors"));
  p.subsample_cycles = static_cast<std::uint64_t>(cfg.integer("region_accumulator.subsample_cycles"));
  p.queue_depth = static_cast<std::uint64_t>(cfg.integer("region_accumulator.queue_depth"));
  p.clear_cycles_per_pixel = cfg.real("region_accumulator.clear_cycles_per_pixel");
  p.steal_cycles_per_pixel = cfg.real("reconstruction.steal_cycles_per_pixel");
  p.tile_cache_bandwidth = config::tile_cache_tile_bandwidth(cfg);
  p.tile_cache_tiles = config::tile_cache_tiles(cfg);
  p.warp_reads = cfg.flag("tile_cache.warp_reads");
  p.agp_bandwidth = cfg.real("agp.bandwidth");
  p.agp_latency = seconds(cfg.real("agp.latency"));
  p.ring_bandwidth = cfg.real("ring.bandwidth");
  p.ring_hop_latency = seconds(cfg.real("ring.hop_latency"));
  p.ring_buffer_depth = static_cast<int>(cfg.integer("ring.buffer_depth"));
  p.bin_header_bytes = cfg.real("host.bin_header_bytes");
  p.bin_entry_bytes = cfg.real("host.bin_entry_bytes");
  p.forward_request_bytes = cfg.real("host.forward_request_bytes");
  p.reconstruction_cycles_per_pixel = cfg.real("reconstruction.cycles_per_pixel");
  p.pixel_bytes = cfg.real("frame_buffer.pixel_bytes");
  return p;
}

}  // namespace we::model
