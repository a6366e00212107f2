// Timing of one resource that moves bytes (an AGP link, a ring link, a tile-cache port): a
// transfer of b bytes keeps it busy serialization(b) and reaches the far end latency later. The
// class holds the figures and counts what the resource did; who waits for it is the caller's:
// at `lt` every transfer sees an idle link (transfer()), at `at` a server process decides when a
// transfer starts and records it (record()). Durations are rounded to the kernel's picosecond once
// each (timing.md: ps(x)).
#pragma once

#include <cmath>
#include <cstdint>
#include <systemc>

namespace we::model {

class LinkTrace;

// ps(x): `seconds` as the kernel's time, rounded to the nearest picosecond (half up), as timing.md states.
inline sc_core::sc_time kernel_time(double seconds) {
  return sc_core::sc_time::from_value(static_cast<sc_dt::uint64>(std::floor(seconds * 1e12 + 0.5)));
}

class LinkTiming {
 public:
  LinkTiming() = default;
  LinkTiming(double bandwidth_bytes_per_s, sc_core::sc_time latency)
      : bandwidth_(bandwidth_bytes_per_s), latency_(latency) {}

  // An uncontended transfer starting at absolute time `start`: recorded, and when its last byte
  // reaches the far end (store and forward: serialization, then latency).
  sc_core::sc_time transfer(const sc_core::sc_time& start, std::uint64_t bytes) {
    record(start, bytes);
    return start + serialization(bytes) + latency_;
  }
  // A transfer that starts at `start` (now or later), as a server decided.
  void record(const sc_core::sc_time& start, std::uint64_t bytes);

  sc_core::sc_time serialization(std::uint64_t bytes) const {
    return kernel_time(static_cast<double>(bytes) / bandwidth_);
  }
  const sc_core::sc_time& latency() const { return latency_; }
  const sc_core::sc_time& busy() const { return busy_; }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t transfers() const { return transfers_; }
  // Reports every transfer's busy interval to `trace` (nullptr: none, the default).
  void set_trace(LinkTrace* trace) { trace_ = trace; }
  bool traced() const { return trace_ != nullptr; }
  // At `at`: what waits for the resource now, for the trace.
  void waiting(int n);
  // At `at`: `n` messages (requests, at a port) are held for it now, those on their way in included.
  void queued(std::uint64_t n) {
    queued_ = n;
    if (n > high_water_) high_water_ = n;
  }
  // The most held at once since the last call.
  std::uint64_t take_queue_high_water() {
    const std::uint64_t most = high_water_;
    high_water_ = queued_;
    return most;
  }

 private:
  double bandwidth_ = 1;
  sc_core::sc_time latency_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time busy_ = sc_core::SC_ZERO_TIME;
  std::uint64_t bytes_ = 0;
  std::uint64_t transfers_ = 0;
  std::uint64_t queued_ = 0, high_water_ = 0;
  LinkTrace* trace_ = nullptr;
};

}  // namespace we::model
