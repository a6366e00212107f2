// AGP: a whole message crosses the link before the host stop sees it.
#include "model/engine/interconnect/agp_link.hpp"

namespace we::model {

AgpLink::AgpLink(sc_core::sc_module_name name, const LinkTiming& timing, Arbiter* arbiter, Slots* host_stop)
    : RingDevice(name, "from_host"),
      RoundResource(arbiter),
      timing_(timing),
      arbiter_(arbiter),
      host_stop_(host_stop) {}

void AgpLink::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (!arbiter_) {
    const sc_core::sc_time now = sc_core::sc_time_stamp();
    delay = timing_.transfer(now + delay, trans.get_data_length()) - now;
    to_ring->b_transport(trans, delay);
    return;
  }
  RingRoute* r = nullptr;
  trans.get_extension(r);
  sc_assert(r != nullptr && delay == sc_core::SC_ZERO_TIME);  // at `at` the host gives its stream now
  queue_.push_back({*r, trans.get_data_length()});
  timing_.queued(queue_.size());
  arbiter_->wake();
}

void AgpLink::decide() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (!queue_.empty() && !(free_at_ > now) && host_stop_->free() > 0) {
    const Queued m = queue_.front();
    queue_.pop_front();
    timing_.queued(queue_.size());
    host_stop_->reserve();
    sc_core::sc_time delay = arbiter_->start(timing_, free_at_, m.bytes);
    send(m.route, m.bytes, delay);
  }
  timing_.waiting(static_cast<int>(queue_.size()));
}

}  // namespace we::model
