// The reconstruction buffer (paper 2.4): filters a finished region while the region accumulator
// fills the other half of its double-buffered warpbuffer, then sends the pixels to the frame
// buffer. A swap waits while the previous region is still being filtered and, at `at`, until its
// pixel message has left the node's ring stop (the buffer holds the pixels until then, so a
// congested ring holds the node). It serves its own accumulator alone, in order (timing.md).
#pragma once

#include <cstdint>
#include <systemc>

#include "model/engine/engine_params.hpp"
#include "model/engine/node/network_interface.hpp"

namespace we::model {

class ReconstructionBuffer : public sc_core::sc_module {
 public:
  // `contended` at `at`: the buffer is free once its pixels have left (left()), not once filtered.
  ReconstructionBuffer(sc_core::sc_module_name name, const EngineParams& p, NetworkInterface& ni, int frame_buffer_stop,
                       bool contended);

  // When it can take the next region, once that is known (false while its pixels wait at the stop).
  bool free_at(sc_core::sc_time& at) const {
    at = free_at_;
    return !holding_;
  }
  // Notified when the pixels it held have left.
  const sc_core::sc_event& freed() const { return freed_; }
  // When the last region's filtering ended (its pixel message entered the stop).
  const sc_core::sc_time& filtered_at() const { return filtered_at_; }
  // Takes region `region` of `pixels` pixels at `at` (once free), filters it and sends its pixels
  // to the frame buffer when done.
  void filter(int region, int frame, std::uint64_t pixels, const sc_core::sc_time& at);
  // The node's ring stop started sending the pixels (at `at`).
  void left();
  sc_core::sc_time filter_time(std::uint64_t pixels) const;

  const sc_core::sc_time& busy() const { return busy_; }

 private:
  NetworkInterface& ni_;
  int fb_stop_;
  double cycles_per_pixel_, clock_hz_, pixel_bytes_;
  bool contended_, holding_ = false;
  sc_core::sc_event freed_;
  sc_core::sc_time filtered_at_ = sc_core::SC_ZERO_TIME, free_at_ = sc_core::SC_ZERO_TIME;
  sc_core::sc_time busy_ = sc_core::SC_ZERO_TIME;
};

}  // namespace we::model
