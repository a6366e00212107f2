// AGP: the whole transfer crosses the link before the host stop sees its head.
#include "model/engine/interconnect/agp_link.hpp"

namespace we::model {

AgpLink::AgpLink(sc_core::sc_module_name name, const LinkTiming& timing)
    : sc_module(name), from_host("from_host"), to_ring("to_ring"), timing_(timing) {
  from_host.register_b_transport(this, &AgpLink::b_transport);
}

void AgpLink::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  delay = timing_.transfer(now + delay, trans.get_data_length()) - now;
  to_ring->b_transport(trans, delay);
}

}  // namespace we::model
