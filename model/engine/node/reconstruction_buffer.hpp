// The reconstruction buffer (paper 2.4): filters a finished region while the region accumulator
// fills the other half of its double-buffered warpbuffer, then sends the pixels to the frame
// buffer. Taking a region while the previous one is still being filtered stalls the accumulator.
#pragma once

#include <cstdint>
#include <deque>

#include <systemc>

#include "model/engine/engine_params.hpp"
#include "model/engine/interconnect/timeline.hpp"
#include "model/engine/node/network_interface.hpp"

namespace we::model {

struct FinishedRegion {
  int region = 0;
  int frame = 0;
  std::uint64_t pixels = 0;
  sc_core::sc_time ready;  // absolute time the accumulator swapped it out
};

// Time to filter `pixels` pixels at `cycles_per_pixel` cycles of the warp-array clock.
inline sc_core::sc_time filter_time(std::uint64_t pixels, double cycles_per_pixel, double clock_hz) {
  return sc_core::sc_time(static_cast<double>(pixels) * cycles_per_pixel / clock_hz, sc_core::SC_SEC);
}

class ReconstructionBuffer : public sc_core::sc_module {
 public:
  ReconstructionBuffer(sc_core::sc_module_name name, const EngineParams& p, NetworkInterface& ni, int frame_buffer_stop);

  // Hands over a region at local time `at`; returns when the accumulator may go on (later than
  // `at` if the previous region is still being filtered: the double buffer is full).
  sc_core::sc_time take(const FinishedRegion& r, sc_core::sc_time at);

  const sc_core::sc_time& busy() const { return busy_; }

 private:
  void run();

  NetworkInterface& ni_;
  int fb_stop_;
  double cycles_per_pixel_, clock_hz_, pixel_bytes_;
  bool decoupled_;
  std::deque<FinishedRegion> pending_;
  sc_core::sc_event pending_event_;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;  // when the buffer can take the next region
  sc_core::sc_time busy_ = sc_core::SC_ZERO_TIME;
};

}  // namespace we::model
