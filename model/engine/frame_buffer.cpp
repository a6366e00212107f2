// Frame buffer: counts regions, swaps on the last.
#include "model/engine/frame_buffer.hpp"

#include "model/engine/interconnect/ring.hpp"

namespace we::model {

FrameBuffer::FrameBuffer(sc_core::sc_module_name name) : sc_module(name), from_ring("from_ring") {
  from_ring.register_b_transport(this, &FrameBuffer::b_transport);
}

void FrameBuffer::expect(int frame, int regions) {
  frame_ = frame;
  expected_ = regions;
  received_ = 0;
  swap_time_ = sc_core::sc_time_stamp();
}

void FrameBuffer::b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  if (r->message == RingMessage::pixels && r->frame == frame_) {
    ++received_;
    const sc_core::sc_time at = sc_core::sc_time_stamp() + delay;
    if (at > swap_time_) swap_time_ = at;
    if (received_ == expected_) {
      ++swaps_;
      swapped_.notify(delay);
    }
  }
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
}

}  // namespace we::model
