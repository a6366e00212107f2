// Ring stops forward transactions hop by hop until their destination.
#include "model/interconnect/ring.hpp"

#include <string>

namespace we::model {

RingStop::RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link)
    : sc_module(name), upstream("upstream"), downstream("downstream"), inject("inject"), eject("eject"),
      index_(index), link_(link) {
  upstream.register_b_transport(this, &RingStop::route);
  inject.register_b_transport(this, &RingStop::route);
}

void RingStop::route(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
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
  delay = link_.pass(now + delay, trans.get_data_length()) - now;
  downstream->b_transport(trans, delay);
}

Ring::Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
           bool contended)
    : sc_module(name) {
  for (int i = 0; i < stops; ++i)
    stops_.push_back(std::make_unique<RingStop>(("stop_" + std::to_string(i)).c_str(), i,
                                                LinkTiming(bandwidth_bytes_per_s, hop_latency, contended)));
  for (int i = 0; i < stops; ++i) stops_[static_cast<std::size_t>(i)]->downstream.bind(stop((i + 1) % stops).upstream);
}

}  // namespace we::model
