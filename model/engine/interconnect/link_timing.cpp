// Counting what a link did.
#include "model/engine/interconnect/link_timing.hpp"

#include "model/engine/interconnect/link_trace.hpp"

namespace we::model {

void LinkTiming::record(const sc_core::sc_time& start, std::uint64_t bytes) {
  const sc_core::sc_time ser = serialization(bytes);
  if (trace_) trace_->busy(start, start + ser);
  busy_ += ser;
  bytes_ += bytes;
  ++transfers_;
}

void LinkTiming::waiting(int n) {
  if (trace_) trace_->waiting(n);
}

}  // namespace we::model
