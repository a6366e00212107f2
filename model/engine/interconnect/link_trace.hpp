// A link's busy signal for the VCD trace. Link timing is computed, not stepped, so each transfer's
// busy interval is queued as two edges and a method replays them at their times. Exists only when
// tracing is on: an untraced link pays nothing.
#pragma once

#include <map>
#include <string>
#include <systemc>

#include "model/engine/trace_layout.hpp"

namespace we::model {

class LinkTrace : public sc_core::sc_module {
 public:
  // Traces `prefix`.busy, and with `queues` (at `at`) `prefix`.waiting.
  LinkTrace(sc_core::sc_module_name name, TraceLayout& layout, const std::string& prefix, bool queues);

  // The link is busy over [start, end) (absolute times, not before now).
  void busy(const sc_core::sc_time& start, const sc_core::sc_time& end);
  // At `at`: `n` messages (requests, at a port) wait for it now, present and not yet started.
  void waiting(int n);

 private:
  void replay();
  sc_core::sc_signal<bool> busy_;
  sc_core::sc_signal<int> waiting_;
  sc_core::sc_event_queue edges_event_;
  std::multimap<sc_core::sc_time, int> edges_;  // +1 at a start, -1 at an end
  int active_ = 0;
};

}  // namespace we::model
