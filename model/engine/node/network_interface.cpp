// Network interface: tile arrivals, forwards to peers, and sends.
#include "model/engine/node/network_interface.hpp"

namespace we::model {

NetworkInterface::NetworkInterface(sc_core::sc_module_name name, int stop, std::uint64_t tile_bytes, TileCache& cache,
                                   bool contended)
    : RingDevice(name, "from_ring"), stop_(stop), tile_bytes_(tile_bytes), cache_(cache), contended_(contended) {
  if (!contended_) {
    SC_HAS_PROCESS(NetworkInterface);
    SC_METHOD(send_forwards);
    sensitive << forward_due_;
    dont_initialize();
  }
}

void NetworkInterface::send_forwards() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  while (!forwards_.empty() && !(forwards_.begin()->first > now)) {
    const auto [tile, to] = forwards_.begin()->second;
    forwards_.erase(forwards_.begin());
    forward(tile, to, now);
  }
}

bool NetworkInterface::arrival(contract::TileId tile, sc_core::sc_time& at) const {
  const auto it = arrived_.find(tile);
  if (it == arrived_.end()) return false;
  at = it->second;
  return true;
}

bool NetworkInterface::bin_arrival(std::size_t job, sc_core::sc_time& at) const {
  const auto it = bins_.find(job);
  if (it == bins_.end()) return false;
  at = it->second;
  return true;
}

void NetworkInterface::send(RingRoute route, unsigned bytes, sc_core::sc_time& delay) {
  route.src = stop_;
  RingDevice::send(route, bytes, delay);
}

void NetworkInterface::written(contract::TileId tile, const sc_core::sc_time& at) {
  arrived_[tile] = at;
  arrived_event_.notify(sc_core::SC_ZERO_TIME);
}

void NetworkInterface::forward(contract::TileId tile, int to, const sc_core::sc_time& at) {
  RingRoute fwd;
  fwd.dst = to;
  fwd.message = RingMessage::tile;
  fwd.tile = tile;
  fwd.frame = frame_;
  sc_core::sc_time d = at - sc_core::sc_time_stamp();
  send(fwd, static_cast<unsigned>(tile_bytes_), d);
}

void NetworkInterface::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  frame_ = r->frame;
  const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;
  if (r->message == RingMessage::bin) {  // to the warp array's work list: no tile-cache access
    bins_[static_cast<std::size_t>(r->region)] = at;
    arrived_event_.notify(sc_core::SC_ZERO_TIME);
    return;
  }
  const bool tile = r->message == RingMessage::tile;
  if (!tile && r->message != RingMessage::forward_request) return;
  if (contended_) {  // the port serves it when its turn comes
    cache_.request({at, tile ? TileCache::Use::write : TileCache::Use::forward, r->tile, r->forward_to});
    return;
  }
  const sc_core::sc_time end = cache_.access(at, tile_bytes_);
  if (tile) {
    written(r->tile, end);
  } else {
    forwards_.emplace(end, std::make_pair(r->tile, r->forward_to));
    forward_due_.notify(end - sc_core::sc_time_stamp());
  }
}

}  // namespace we::model
