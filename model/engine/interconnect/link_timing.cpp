// Transfer timing with and without contention.
#include "model/engine/interconnect/link_timing.hpp"

#include "model/engine/interconnect/link_trace.hpp"

namespace we::model {

sc_core::sc_time LinkTiming::pass(sc_core::sc_time head, std::uint64_t bytes) {
  const sc_core::sc_time ser = serialization(bytes);
  if (contended_) {
    if (free_at_ > head) head = free_at_;
    free_at_ = head + ser;
  }
  if (trace_) trace_->busy(head, head + ser);
  busy_ += ser;
  bytes_ += bytes;
  ++transfers_;
  return head + latency_;
}

}  // namespace we::model
