// Network interface: tile arrivals, forwards to peers, and sends.
#include "model/engine/node/network_interface.hpp"

namespace we::model {

void send_on_ring(tlm::tlm_fw_transport_if<>* socket, const RingRoute& route, unsigned bytes, sc_core::sc_time& delay) {
  RingPayload p(route, bytes);
  socket->b_transport(p.trans, delay);
}

NetworkInterface::NetworkInterface(sc_core::sc_module_name name, int stop, std::uint64_t tile_bytes, TileCache& cache)
    : sc_module(name), from_ring("from_ring"), to_ring("to_ring"), stop_(stop), tile_bytes_(tile_bytes), cache_(cache) {
  from_ring.register_b_transport(this, &NetworkInterface::b_transport);
  SC_HAS_PROCESS(NetworkInterface);
  SC_METHOD(take_arrivals);
  sensitive << arriving_.event();
  dont_initialize();
}

void NetworkInterface::take_arrivals() {
  arriving_.take_due([this](const ArrivalQueue::Arrival& a) { receive(a.route, sc_core::SC_ZERO_TIME); });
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
  // With contention its tile-cache port is reserved in time order: a message waits until it arrives.
  if (cache_.port().contended()) arriving_.offer(trans, delay);
  else receive(*r, delay);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

void NetworkInterface::receive(const RingRoute& msg, const sc_core::sc_time& delay) {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (msg.message == RingMessage::tile) {
    // The tile is usable once written into the tile cache.
    arrived_[msg.tile] = cache_.access(now + delay, tile_bytes_);
    arrived_event_.notify(sc_core::SC_ZERO_TIME);
  } else if (msg.message == RingMessage::forward_request) {
    // The host found the tile in this node's cache: read it and send it on to the peer.
    sc_core::sc_time d = cache_.access(now + delay, tile_bytes_) - now;
    RingRoute fwd;
    fwd.dst = msg.forward_to;
    fwd.message = RingMessage::tile;
    fwd.tile = msg.tile;
    fwd.frame = msg.frame;
    send(fwd, static_cast<unsigned>(tile_bytes_), d);
  }
}

}  // namespace we::model
