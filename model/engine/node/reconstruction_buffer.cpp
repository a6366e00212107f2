// Reconstruction buffer: filter, then pixels over the ring to the frame buffer.
#include "model/engine/node/reconstruction_buffer.hpp"

namespace we::model {

ReconstructionBuffer::ReconstructionBuffer(sc_core::sc_module_name name, const EngineParams& p, NetworkInterface& ni,
                                           int frame_buffer_stop)
    : sc_module(name), ni_(ni), fb_stop_(frame_buffer_stop), cycles_per_pixel_(p.reconstruction_cycles_per_pixel),
      clock_hz_(p.clock_hz), pixel_bytes_(p.pixel_bytes), decoupled_(p.decoupled()) {
  SC_HAS_PROCESS(ReconstructionBuffer);
  SC_THREAD(run);
}

sc_core::sc_time ReconstructionBuffer::take(const FinishedRegion& r, sc_core::sc_time at) {
  // The accumulator waits for the buffer half the filter still reads.
  const sc_core::sc_time start = at > free_at_ ? at : free_at_;
  free_at_ = start + filter_time(r.pixels, cycles_per_pixel_, clock_hz_);
  FinishedRegion q = r;
  q.ready = start;
  pending_.push_back(q);  // only the hand-over: the timing is in free_at_
  pending_event_.notify(sc_core::SC_ZERO_TIME);
  return start;
}

void ReconstructionBuffer::run() {
  Timeline time(decoupled_);
  for (;;) {
    while (pending_.empty()) sc_core::wait(pending_event_);
    const FinishedRegion r = pending_.front();
    pending_.pop_front();
    time.advance_to(r.ready);
    const sc_core::sc_time f = filter_time(r.pixels, cycles_per_pixel_, clock_hz_);
    busy_ += f;
    time.advance(f);
    RingRoute route;
    route.dst = fb_stop_;
    route.message = RingMessage::pixels;
    route.region = r.region;
    route.frame = r.frame;
    sc_core::sc_time d = time.offset();
    ni_.send(route, static_cast<unsigned>(static_cast<double>(r.pixels) * pixel_bytes_), d);
    time.sync();
  }
}

}  // namespace we::model
