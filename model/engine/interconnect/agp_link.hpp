// The host's AGP link into the ring's host stop (paper 3.2: AGP 2x 533 MB/s, 4x 1 GB/s).
#pragma once

#include <systemc>
#include <tlm>
#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

class AgpLink : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<AgpLink> from_host;
  tlm_utils::simple_initiator_socket<AgpLink> to_ring;

  AgpLink(sc_core::sc_module_name name, const LinkTiming& timing);
  const LinkTiming& timing() const { return timing_; }
  LinkTiming& timing() { return timing_; }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  LinkTiming timing_;
};

}  // namespace we::model
