// The WarpEngine's ring (paper 2.4, Fig. 3): TLM-2.0 stops, one a device (stop 0 the host port,
// 1..N the nodes, N+1 the frame buffer), each link one way to the next stop. A transaction carries
// a RingRoute extension naming its source and destination stop; every stop it passes adds its
// outgoing link's hop latency (and, with contention, waits for the link); the destination adds the
// serialization once and hands the transaction to its device.
// With contention (`at`) a stop takes each transaction at the time its head arrives (it waits in
// the stop's arrival queue until then), so every link is reserved in time order, first come first
// served, and never idles while a transfer offered to it waits. A stop holds at most
// `buffer_depth` transactions waiting for its outgoing link: one arriving at a full stop is taken
// only when the oldest waiting one leaves, and until then it holds the link (or the feeder: AGP at
// the host stop) it came on, so back-pressure moves upstream. Times are computed when a
// transaction is taken, so a full ring slows down but cannot deadlock.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <vector>

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "model/contract/ids.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

enum class RingMessage : std::uint8_t { tile, forward_request, pixels };

struct RingRoute : tlm::tlm_extension<RingRoute> {
  int src = 0, dst = 0;
  RingMessage message = RingMessage::tile;
  contract::TileId tile;          // tile and forward_request
  int forward_to = 0;         // forward_request: the stop the tile goes to
  int region = 0;             // pixels
  int frame = 0;

  tlm::tlm_extension_base* clone() const override { return new RingRoute(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override { *this = static_cast<const RingRoute&>(other); }
};

// One ring message as a TLM payload (no data is carried: the model times bytes, it does not copy
// them); the extension lives as long as the payload.
struct RingPayload {
  tlm::tlm_generic_payload trans;
  RingRoute route;
  RingPayload(const RingRoute& r, unsigned bytes);
  ~RingPayload() { trans.clear_extension(&route); }
  RingPayload(const RingPayload&) = delete;
  RingPayload& operator=(const RingPayload&) = delete;
};

// Transactions held until the time their head arrives, then handed to `take` in arrival order (at
// equal times, in the order they were offered): what makes a receiver reserve its resources in
// time order, whatever order the senders' threads ran in.
class ArrivalQueue {
 public:
  struct Arrival {
    RingRoute route;
    unsigned bytes;
  };
  void offer(const tlm::tlm_generic_payload& trans, const sc_core::sc_time& delay);
  sc_core::sc_event_queue& event() { return event_; }
  // Hands every arrival due now to `take`.
  template <class F>
  void take_due(F&& take) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    while (!due_.empty() && !(due_.begin()->first > now)) {
      const Arrival a = due_.begin()->second;
      due_.erase(due_.begin());
      take(a);
    }
  }

 private:
  std::multimap<sc_core::sc_time, Arrival> due_;
  sc_core::sc_event_queue event_;
};

class RingStop : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<RingStop> upstream;       // from the previous stop
  tlm_utils::simple_initiator_socket<RingStop> downstream;  // to the next stop
  // A device may only send (the host port) or only receive (the frame buffer): both optional.
  tlm_utils::simple_target_socket_optional<RingStop> inject;    // from this stop's device
  tlm_utils::simple_initiator_socket_optional<RingStop> eject;  // to this stop's device

  // `buffer_depth`: transactions the stop holds for its outgoing link (only with contention).
  RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link, int buffer_depth);
  const LinkTiming& link() const { return link_; }
  LinkTiming& link() { return link_; }
  // What feeds the inject socket over a link of its own (AGP at the host stop): held when the stop is full.
  void set_inject_feeder(LinkTiming* feeder) { inject_feeder_ = feeder; }
  void set_upstream_link(LinkTiming* link) { upstream_link_ = link; }
  // Total time transactions waited to be taken by this stop (its buffer full).
  const sc_core::sc_time& blocked() const { return blocked_; }

 private:
  void from_upstream(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) { arrive(trans, delay, upstream_); }
  void from_device(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) { arrive(trans, delay, injected_); }
  // At `at` a transaction waits in its queue (one a feeder, for the back-pressure) until its head
  // arrives; at lt it is routed at once.
  void arrive(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay, ArrivalQueue& queue);
  void take_arrivals();
  void route(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay, LinkTiming* feeder);
  int index_;
  LinkTiming link_;  // the link from this stop to the next
  std::size_t depth_;
  std::deque<sc_core::sc_time> departures_;  // when the last depth_ transactions started on link_
  LinkTiming* upstream_link_ = nullptr;
  LinkTiming* inject_feeder_ = nullptr;
  ArrivalQueue upstream_, injected_;
  sc_core::sc_time blocked_ = sc_core::SC_ZERO_TIME;
};

class Ring : public sc_core::sc_module {
 public:
  // `stops` stops; each link of `bandwidth` B/s and `hop_latency`; contention as `contended`,
  // and then each stop holding `buffer_depth` transactions.
  Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
       bool contended, int buffer_depth);
  RingStop& stop(int i) { return *stops_[static_cast<std::size_t>(i)]; }
  int stops() const { return static_cast<int>(stops_.size()); }
  int hops(int from, int to) const { return (to - from + stops()) % stops(); }

 private:
  std::vector<std::unique_ptr<RingStop>> stops_;
};

}  // namespace we::model
