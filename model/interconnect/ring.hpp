// The WarpEngine's ring (paper 2.4, Fig. 3): TLM-2.0 stops, one a device (stop 0 the host port,
// 1..N the nodes, N+1 the frame buffer), each link one way to the next stop. A transaction carries
// a RingRoute extension naming its source and destination stop; every stop it passes adds its
// outgoing link's hop latency (and, with contention, waits for the link); the destination adds the
// serialization once and hands the transaction to its device.
#pragma once

#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "host/ids.hpp"
#include "model/interconnect/link_timing.hpp"

namespace we::model {

enum class RingMessage : std::uint8_t { tile, forward_request, pixels };

struct RingRoute : tlm::tlm_extension<RingRoute> {
  int src = 0, dst = 0;
  RingMessage message = RingMessage::tile;
  host::TileId tile;          // tile and forward_request
  int forward_to = 0;         // forward_request: the stop the tile goes to
  int region = 0;             // pixels
  int frame = 0;

  tlm::tlm_extension_base* clone() const override { return new RingRoute(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override { *this = static_cast<const RingRoute&>(other); }
};

class RingStop : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<RingStop> upstream;       // from the previous stop
  tlm_utils::simple_initiator_socket<RingStop> downstream;  // to the next stop
  // A device may only send (the host port) or only receive (the frame buffer): both optional.
  tlm_utils::simple_target_socket_optional<RingStop> inject;    // from this stop's device
  tlm_utils::simple_initiator_socket_optional<RingStop> eject;  // to this stop's device

  RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link);
  const LinkTiming& link() const { return link_; }
  LinkTiming& link() { return link_; }

 private:
  void route(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  int index_;
  LinkTiming link_;  // the link from this stop to the next
};

class Ring : public sc_core::sc_module {
 public:
  // `stops` stops; each link of `bandwidth` B/s and `hop_latency`; contention as `contended`.
  Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
       bool contended);
  RingStop& stop(int i) { return *stops_[static_cast<std::size_t>(i)]; }
  int stops() const { return static_cast<int>(stops_.size()); }
  int hops(int from, int to) const { return (to - from + stops()) % stops(); }

 private:
  std::vector<std::unique_ptr<RingStop>> stops_;
};

}  // namespace we::model
