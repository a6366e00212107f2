// A node's network interface (paper 2.4): its ring stop's device. It takes in tiles (writing them
// to the tile cache and noting when each is there), serves the host's forward requests by reading
// a tile from its cache and sending it to a peer, and sends finished pixels to the frame buffer.
#pragma once

#include <unordered_map>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "model/contract/ids.hpp"
#include "model/engine/interconnect/ring.hpp"
#include "model/engine/node/tile_cache.hpp"

namespace we::model {

class NetworkInterface : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<NetworkInterface> from_ring;
  tlm_utils::simple_initiator_socket<NetworkInterface> to_ring;

  NetworkInterface(sc_core::sc_module_name name, int stop, std::uint64_t tile_bytes, TileCache& cache);

  // When `tile` is in the tile cache, or SC_ZERO_TIME with false if it has not arrived this frame.
  bool arrival(contract::TileId tile, sc_core::sc_time& at) const;
  const sc_core::sc_event& tile_arrived() const { return arrived_event_; }
  void new_frame() { arrived_.clear(); }

  // Sends `bytes` to ring stop `dst` with the given route; `delay` in and out as in b_transport.
  void send(RingRoute route, unsigned bytes, sc_core::sc_time& delay);

  int stop() const { return stop_; }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void take_arrivals();
  // A message whose head arrives `delay` from now: a tile written into the cache, a forward read
  // from it and sent on.
  void receive(const RingRoute& msg, const sc_core::sc_time& delay);

  int stop_;
  std::uint64_t tile_bytes_;
  TileCache& cache_;
  std::unordered_map<contract::TileId, sc_core::sc_time> arrived_;
  sc_core::sc_event arrived_event_;
  ArrivalQueue arriving_;  // at `at`
};

// Sends one ring message from `socket` (no data is carried: the model times bytes, it does not copy them).
void send_on_ring(tlm::tlm_fw_transport_if<>* socket, const RingRoute& route, unsigned bytes, sc_core::sc_time& delay);

}  // namespace we::model
