// A node's tile cache (paper 3.2): commodity SDRAM holding reference tiles and warp-array
// instructions. Its port is shared by tiles arriving, tiles read by the warp array and tiles read
// for forwarding to a peer; the share kept for instructions is not available to tiles.
#pragma once

#include <cstdint>

#include <systemc>

#include "model/engine/engine_params.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

class TileCache : public sc_core::sc_module {
 public:
  TileCache(sc_core::sc_module_name name, const EngineParams& p)
      : sc_module(name), port_(p.tile_cache_bandwidth, sc_core::SC_ZERO_TIME, p.contended()),
        capacity_tiles_(p.tile_cache_tiles) {}

  // One access of `bytes` offered at absolute time `at`; returns when it completes.
  sc_core::sc_time access(sc_core::sc_time at, std::uint64_t bytes) { return port_.transfer(at, bytes); }

  std::uint64_t capacity_tiles() const { return capacity_tiles_; }
  const LinkTiming& port() const { return port_; }
  LinkTiming& port() { return port_; }

 private:
  LinkTiming port_;
  std::uint64_t capacity_tiles_;
};

}  // namespace we::model
