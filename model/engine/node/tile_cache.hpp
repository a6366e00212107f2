// A node's tile cache (paper 3.2): commodity SDRAM holding reference tiles and warp-array
// instructions. Its port is shared by tiles arriving (writes), tiles read for forwarding to a peer
// and, with tile_cache.warp_reads, the warp array's loads; the share kept for instructions is not
// available to tiles. At `lt` every access sees an idle port; at `at` (timing.md) the port is a
// process that serves the requests present, oldest first, one at a time; a forward only once the
// node's ring stop has an injection slot for the tile, so a congested ring holds forwards, not
// the port.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <systemc>
#include <tuple>

#include "model/contract/ids.hpp"
#include "model/engine/engine_params.hpp"
#include "model/engine/interconnect/arbiter.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

class TileCache : public sc_core::sc_module, private RoundResource {
 public:
  enum class Use : std::uint8_t { write, forward, load };  // in this order at equal times
  struct Request {
    sc_core::sc_time at;  // made at (present from then)
    Use use = Use::write;
    contract::TileId tile;
    int forward_to = 0;  // a forward's destination stop
    bool operator<(const Request& o) const {
      return std::make_tuple(at.value(), static_cast<int>(use), tile.key(), forward_to) <
             std::make_tuple(o.at.value(), static_cast<int>(o.use), o.tile.key(), o.forward_to);
    }
  };
  // Told when a request starts, and when it will end.
  using Served = std::function<void(const Request&, const sc_core::sc_time& end)>;

  // `arbiter` only at `at`.
  TileCache(sc_core::sc_module_name name, const EngineParams& p, Arbiter* arbiter);

  // At `lt`: one access of `bytes` at absolute time `at`; when it completes.
  sc_core::sc_time access(sc_core::sc_time at, std::uint64_t bytes) { return port_.transfer(at, bytes); }
  // At `at`: a request of a tile's bytes, made at r.at (now or later); `served` hears of it as it starts.
  void request(const Request& r);
  void set_served(Served served) { served_ = std::move(served); }
  // The injection buffer of the node's ring stop, where forwarded tiles go (at `at`).
  void set_injection(Slots* slots) { injection_ = slots; }

  std::uint64_t capacity_tiles() const { return capacity_tiles_; }
  const LinkTiming& port() const { return port_; }
  LinkTiming& port() { return port_; }

 private:
  void decide() override;  // the port's round at `at`: the first present request that can start
  LinkTiming port_;
  std::uint64_t capacity_tiles_, tile_bytes_;
  Arbiter* arbiter_;
  std::multiset<Request> forwards_, others_;  // forwards apart: they may wait while the others go
  Served served_;
  Slots* injection_ = nullptr;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;
};

}  // namespace we::model
