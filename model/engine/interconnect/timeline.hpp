// A thread's view of time. At `lt` it runs ahead of the kernel by up to the global quantum
// (TLM-2.0 temporal decoupling); at `at` it waits for every delay, so shared resources are
// reserved in global time order.
#pragma once

#include <tlm_utils/tlm_quantumkeeper.h>

#include <systemc>

namespace we::model {

class Timeline {
 public:
  explicit Timeline(bool decoupled) : decoupled_(decoupled) { qk_.reset(); }

  // Absolute local time of the calling thread.
  sc_core::sc_time now() const { return decoupled_ ? qk_.get_current_time() : sc_core::sc_time_stamp(); }

  void advance(const sc_core::sc_time& d) {
    if (!decoupled_) {
      if (d > sc_core::SC_ZERO_TIME) sc_core::wait(d);
      return;
    }
    qk_.inc(d);
    if (qk_.need_sync()) qk_.sync();
  }

  // Moves local time forward to `t` (no-op if already past it).
  void advance_to(const sc_core::sc_time& t) {
    if (t > now()) advance(t - now());
  }

  // Catches the kernel up with local time, before waiting on another thread.
  void sync() {
    if (decoupled_) qk_.sync();
  }

  // Local offset to pass as a b_transport delay.
  sc_core::sc_time offset() const { return decoupled_ ? qk_.get_local_time() : sc_core::SC_ZERO_TIME; }

  // After b_transport returned `delay` (which included offset()), take it as the new local time.
  void take(const sc_core::sc_time& delay) { advance_to(sc_core::sc_time_stamp() + delay); }

 private:
  bool decoupled_;
  tlm_utils::tlm_quantumkeeper qk_;
};

}  // namespace we::model
