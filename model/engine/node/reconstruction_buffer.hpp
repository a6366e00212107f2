// The reconstruction buffer (paper 2.4): filters a finished region while the region accumulator
// fills the other half of its double-buffered warpbuffer, then sends the pixels to the frame
// buffer. A swap waits while the previous region is still being filtered. It serves its own
// accumulator alone, in order, so its times follow from the swaps (timing.md).
#pragma once

#include <cstdint>
#include <systemc>

#include "model/engine/engine_params.hpp"
#include "model/engine/node/network_interface.hpp"

namespace we::model {

class ReconstructionBuffer : public sc_core::sc_module {
 public:
  ReconstructionBuffer(sc_core::sc_module_name name, const EngineParams& p, NetworkInterface& ni,
                       int frame_buffer_stop);

  // When it can take the next region (the previous one filtered).
  const sc_core::sc_time& free_at() const { return free_at_; }
  // Takes region `region` of `pixels` pixels at `at` (not before free_at()), filters it and sends
  // its pixels to the frame buffer when done.
  void filter(int region, int frame, std::uint64_t pixels, const sc_core::sc_time& at);
  sc_core::sc_time filter_time(std::uint64_t pixels) const;

  const sc_core::sc_time& busy() const { return busy_; }

 private:
  NetworkInterface& ni_;
  int fb_stop_;
  double cycles_per_pixel_, clock_hz_, pixel_bytes_;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time busy_ = sc_core::SC_ZERO_TIME;
};

}  // namespace we::model
