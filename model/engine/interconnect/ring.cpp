// Ring stops forward transactions hop by hop until their destination.
#include "model/engine/interconnect/ring.hpp"

#include <string>

namespace we::model {

RingPayload::RingPayload(const RingRoute& r, unsigned bytes) : route(r) {
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(static_cast<sc_dt::uint64>(r.dst));
  trans.set_data_ptr(nullptr);
  trans.set_data_length(bytes);
  trans.set_streaming_width(bytes);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  trans.set_extension(&route);
}

void ArrivalQueue::offer(const tlm::tlm_generic_payload& trans, const sc_core::sc_time& delay) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  sc_assert(r != nullptr);
  due_.emplace(sc_core::sc_time_stamp() + delay, Arrival{*r, trans.get_data_length()});
  event_.notify(delay);
}

RingStop::RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link, int buffer_depth)
    : sc_module(name), upstream("upstream"), downstream("downstream"), inject("inject"), eject("eject"),
      index_(index), link_(link), depth_(static_cast<std::size_t>(buffer_depth)) {
  upstream.register_b_transport(this, &RingStop::from_upstream);
  inject.register_b_transport(this, &RingStop::from_device);
  SC_HAS_PROCESS(RingStop);
  SC_METHOD(take_arrivals);
  sensitive << upstream_.event() << injected_.event();
  dont_initialize();
}

void RingStop::arrive(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay, ArrivalQueue& queue) {
  if (link_.contended()) {
    queue.offer(trans, delay);
    trans.set_response_status(tlm::TLM_OK_RESPONSE);
    return;
  }
  route(trans, delay, &queue == &upstream_ ? upstream_link_ : inject_feeder_);
}

void RingStop::take_arrivals() {
  const auto take = [this](LinkTiming* feeder) {
    return [this, feeder](const ArrivalQueue::Arrival& a) {
      RingPayload p(a.route, a.bytes);
      sc_core::sc_time delay = sc_core::SC_ZERO_TIME;
      route(p.trans, delay, feeder);
    };
  };
  // Transit traffic first at equal times: what is on the ring goes before what joins it.
  upstream_.take_due(take(upstream_link_));
  injected_.take_due(take(inject_feeder_));
}

void RingStop::route(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay, LinkTiming* feeder) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  sc_assert(r != nullptr);
  if (r->dst == index_) {
    // The tail arrives one serialization after the head (cut-through), then the device takes it.
    delay += link_.serialization(trans.get_data_length());
    eject->b_transport(trans, delay);
    return;
  }
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const sc_core::sc_time head = now + delay;
  sc_core::sc_time taken = head;
  if (link_.contended()) {
    // Full: a slot frees when the transaction depth_ places ahead starts on the outgoing link.
    if (departures_.size() == depth_ && departures_.front() > taken) taken = departures_.front();
    if (taken > head) {
      blocked_ += taken - head;
      if (feeder) feeder->hold_until(taken + feeder->serialization(trans.get_data_length()));
    }
  }
  const sc_core::sc_time arrives = link_.pass(taken, trans.get_data_length());
  if (link_.contended()) {
    departures_.push_back(arrives - link_.latency());
    if (departures_.size() > depth_) departures_.pop_front();
  }
  delay = arrives - now;
  downstream->b_transport(trans, delay);
}

Ring::Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
           bool contended, int buffer_depth)
    : sc_module(name) {
  for (int i = 0; i < stops; ++i)
    stops_.push_back(std::make_unique<RingStop>(("stop_" + std::to_string(i)).c_str(), i,
                                                LinkTiming(bandwidth_bytes_per_s, hop_latency, contended), buffer_depth));
  for (int i = 0; i < stops; ++i) {
    stops_[static_cast<std::size_t>(i)]->downstream.bind(stop((i + 1) % stops).upstream);
    stop((i + 1) % stops).set_upstream_link(&stop(i).link());
  }
}

}  // namespace we::model
