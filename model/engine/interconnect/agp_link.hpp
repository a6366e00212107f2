// The host's AGP link into the ring's host stop (paper 3.2: AGP 2x 533 MB/s, 4x 1 GB/s). At `lt`
// each message crosses an idle link; at `at` (timing.md) the link is a process that sends the
// host's messages in the order they were given, one at a time, each once the host stop's injection
// buffer has a slot for it (reserved as it starts), so a full ring holds AGP and the host's stream.
#pragma once

#include <deque>
#include <systemc>
#include <tlm>

#include "model/engine/interconnect/arbiter.hpp"
#include "model/engine/interconnect/link_timing.hpp"
#include "model/engine/interconnect/ring.hpp"

namespace we::model {

// `in` (from_host) takes the host port's messages.
class AgpLink : public RingDevice<AgpLink>, private RoundResource {
 public:
  // `arbiter` and `host_stop` only at `at`.
  AgpLink(sc_core::sc_module_name name, const LinkTiming& timing, Arbiter* arbiter, Slots* host_stop);
  const LinkTiming& timing() const { return timing_; }
  LinkTiming& timing() { return timing_; }

 private:
  friend RingDevice<AgpLink>;
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void decide() override;  // the link's round at `at`: the next message, when the host stop has a slot
  LinkTiming timing_;
  Arbiter* arbiter_;
  Slots* host_stop_;
  struct Queued {
    RingRoute route;
    unsigned bytes;
  };
  std::deque<Queued> queue_;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;
};

}  // namespace we::model
