// Timing of one shared resource that moves bytes (an AGP link, a ring link, a tile-cache port):
// a transfer takes latency + bytes / bandwidth. With contention (fidelity `at`) transfers queue
// behind each other; without (`lt`) each sees an idle link. Busy time is kept for utilization.
#pragma once

#include <cstdint>

#include <systemc>

namespace we::model {

class LinkTrace;

class LinkTiming {
 public:
  LinkTiming() = default;
  LinkTiming(double bandwidth_bytes_per_s, sc_core::sc_time latency, bool contended)
      : seconds_per_byte_(1.0 / bandwidth_bytes_per_s), latency_(latency), contended_(contended) {}

  // A transfer of `bytes` whose head is offered at absolute time `head`; returns when the head
  // reaches the far end. The tail follows serialization(bytes) later (cut-through: a path of
  // several links adds each link's latency but serializes once).
  sc_core::sc_time pass(sc_core::sc_time head, std::uint64_t bytes);

  // The far end could not take a transfer until `t` (a full buffer): the link is held until then,
  // so transfers behind it wait too (at `at`). Held, not lengthened: a later hold of the same
  // stretch of time does not add to it.
  void hold_until(const sc_core::sc_time& t) {
    if (contended_ && t > free_at_) free_at_ = t;
  }

  // A transfer over this link alone: when its last byte arrives.
  sc_core::sc_time transfer(sc_core::sc_time start, std::uint64_t bytes) { return pass(start, bytes) + serialization(bytes); }

  sc_core::sc_time serialization(std::uint64_t bytes) const {
    return sc_core::sc_time(static_cast<double>(bytes) * seconds_per_byte_, sc_core::SC_SEC);
  }
  const sc_core::sc_time& latency() const { return latency_; }
  bool contended() const { return contended_; }
  const sc_core::sc_time& busy() const { return busy_; }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t transfers() const { return transfers_; }
  // Reports every transfer's busy interval to `trace` (nullptr: none, the default).
  void set_trace(LinkTrace* trace) { trace_ = trace; }

 private:
  double seconds_per_byte_ = 0;
  sc_core::sc_time latency_ = sc_core::SC_ZERO_TIME;
  bool contended_ = false;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;  // with contention: when the link is next idle
  sc_core::sc_time busy_ = sc_core::SC_ZERO_TIME;
  std::uint64_t bytes_ = 0;
  std::uint64_t transfers_ = 0;
  LinkTrace* trace_ = nullptr;
};

}  // namespace we::model
