// A node's tile cache (paper 3.2): commodity SDRAM holding reference tiles and warp-array
// instructions. Its port is shared by tiles arriving, tiles read by the warp array and tiles read
// for forwarding to a peer; the share kept for instructions is not available to tiles.
#pragma once

#include <cstdint>

#include <systemc>

#include "model/config/config.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

class TileCache : public sc_core::sc_module {
 public:
  TileCache(sc_core::sc_module_name name, const config::Config& cfg, bool contended);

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
