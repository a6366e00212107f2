// Network interface: tile arrivals, forwards to peers, and sends.
#include "model/engine/node/network_interface.hpp"

namespace we::model {

void send_on_ring(tlm::tlm_fw_transport_if<>* socket, const RingRoute& route, unsigned bytes, sc_core::sc_time& delay) {
  tlm::tlm_generic_payload trans;
  RingRoute ext = route;
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(static_cast<sc_dt::uint64>(route.dst));
  trans.set_data_ptr(nullptr);
  trans.set_data_length(bytes);
  trans.set_streaming_width(bytes);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  trans.set_extension(&ext);
  socket->b_transport(trans, delay);
  trans.clear_extension(&ext);  // it lives on this stack frame
}

NetworkInterface::NetworkInterface(sc_core::sc_module_name name, int stop, std::uint64_t tile_bytes, TileCache& cache)
    : sc_module(name), from_ring("from_ring"), to_ring("to_ring"), stop_(stop), tile_bytes_(tile_bytes), cache_(cache) {
  from_ring.register_b_transport(this, &NetworkInterface::b_transport);
}

bool NetworkInterface::arrival(contract::TileId tile, sc_core::sc_time& at) const {
  const auto it = arrived_.find(tile);
  if (it == arrived_.end()) return false;
  at = it->second;
  return true;
}

void NetworkInterface::send(RingRoute route, unsigned bytes, sc_core::sc_time& delay) {
  route.src = stop_;
  send_on_ring(to_ring.operator->(), route, bytes, delay);
}

void NetworkInterface::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (r->message == RingMessage::tile) {
    // The tile is usable once written into the tile cache.
    arrived_[r->tile] = cache_.access(now + delay, tile_bytes_);
    arrived_event_.notify(sc_core::SC_ZERO_TIME);
  } else if (r->message == RingMessage::forward_request) {
    // The host found the tile in this node's cache: read it and send it on to the peer.
    sc_core::sc_time d = cache_.access(now + delay, tile_bytes_) - now;
    RingRoute fwd;
    fwd.dst = r->forward_to;
    fwd.message = RingMessage::tile;
    fwd.tile = r->tile;
    fwd.frame = r->frame;
    send(fwd, static_cast<unsigned>(tile_bytes_), d);
  }
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace we::model
