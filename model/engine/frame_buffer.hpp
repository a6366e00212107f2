// The double-buffered frame buffer (paper 2.4): collects every region's pixels and swaps when the
// last region of the frame has arrived.
#pragma once

#include <tlm_utils/simple_target_socket.h>

#include <systemc>
#include <tlm>

namespace we::model {

class FrameBuffer : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<FrameBuffer> from_ring;

  explicit FrameBuffer(sc_core::sc_module_name name);

  // Starts collecting a frame of `regions` regions.
  void expect(int frame, int regions);
  bool complete() const { return received_ >= expected_; }
  const sc_core::sc_event& swapped() const { return swapped_; }
  const sc_core::sc_time& swap_time() const { return swap_time_; }
  int swaps() const { return swaps_; }

 private:
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  int frame_ = 0, expected_ = 0, received_ = 0, swaps_ = 0;
  sc_core::sc_time swap_time_;
  sc_core::sc_event swapped_;
};

}  // namespace we::model
