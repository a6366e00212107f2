// Ring stops forward transactions hop by hop until their destination.
#include "model/engine/interconnect/ring.hpp"

#include <string>

namespace we::model {

RingStop::RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link, int buffer_depth)
    : sc_module(name), upstream("upstream"), downstream("downstream"), inject("inject"), eject("eject"),
      index_(index), link_(link), depth_(static_cast<std::size_t>(buffer_depth)) {
  upstream.register_b_transport(this, &RingStop::from_upstream);
  inject.register_b_transport(this, &RingStop::from_device);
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
      if (feeder) feeder->stretch_last(taken - head);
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
