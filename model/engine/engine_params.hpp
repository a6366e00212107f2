// The engine's parameters, typed and derived once from the config: the modules read these fields,
// never the config's string keys, and times are sc_time where the kernel uses them.
#pragma once

#include <cstdint>
#include <systemc>

#include "model/config/config.hpp"
#include "model/contract/frame_job.hpp"

namespace we::model {

enum class Fidelity { analytic, lt, at };
enum class TraceLevel { regions, tiles };

struct EngineParams {
  int nodes = 4;
  Fidelity fidelity = Fidelity::lt;
  sc_core::sc_time quantum;  // lt's temporal-decoupling quantum
  TraceLevel trace_level = TraceLevel::regions;

  std::uint64_t tile_samples = 256;  // tile.size^2
  std::uint64_t tile_bytes = 2048;   // config::tile_bytes
  std::uint64_t region_pixels = 0;   // region.width x region.height

  double clock_hz = 300e6;  // the warp array's, which also clocks the sample processors and reconstruction
  std::uint64_t warp_cycles = 2000, output_cycles = 256;

  int sample_processors = 4;
  std::uint64_t subsample_cycles = 4;
  std::uint64_t queue_depth = 64;     // subsamples each sample processor's input queue holds (at)
  double clear_cycles_per_pixel = 0;  // clearing a warpbuffer half, on every sample processor (at)
  double steal_cycles_per_pixel = 1;  // the reconstruction buffer's reads of a half, on every sample processor (at)

  double tile_cache_bandwidth = 0;     // B/s left for tiles (config::tile_cache_tile_bandwidth)
  std::uint64_t tile_cache_tiles = 0;  // capacity in tiles (config::tile_cache_tiles)
  bool warp_reads = false;             // the warp array's loads use the tile-cache port

  double agp_bandwidth = 0;  // B/s
  sc_core::sc_time agp_latency;
  double ring_bandwidth = 0;  // B/s, each link
  sc_core::sc_time ring_hop_latency;
  int ring_buffer_depth = 8;

  // The host's commands: a region job's bin (header, and an entry a tile), a forward request.
  double bin_header_bytes = 16, bin_entry_bytes = 8, forward_request_bytes = 16;
  std::uint64_t bin_bytes(const contract::RegionJob& job) const {
    return static_cast<std::uint64_t>(bin_header_bytes + bin_entry_bytes * static_cast<double>(job.tiles.size()));
  }

  double reconstruction_cycles_per_pixel = 1;
  double pixel_bytes = 4;  // a finished pixel on its way to the frame buffer

  // Shared resources are processes serving queues (timing.md) at `at` only.
  bool contended() const { return fidelity == Fidelity::at; }
  // lt runs ahead of the kernel by up to a quantum.
  bool decoupled() const { return fidelity == Fidelity::lt; }

  static EngineParams from(const config::Config& cfg);
};

}  // namespace we::model
