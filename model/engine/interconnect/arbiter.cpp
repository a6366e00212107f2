// Decision rounds, after each instant's other activity.
#include "model/engine/interconnect/arbiter.hpp"

#include <algorithm>

namespace we::model {

Arbiter& Arbiter::shared() {
  static Arbiter* arbiter = new Arbiter("arbiter");  // lives as long as the kernel, which outlives every engine
  return *arbiter;
}

Arbiter::Arbiter(sc_core::sc_module_name name) : sc_module(name) {
  SC_HAS_PROCESS(Arbiter);
  SC_METHOD(settle);
  sensitive << wake_ << again_;
  dont_initialize();
}

sc_core::sc_time Arbiter::start(LinkTiming& link, sc_core::sc_time& free_at, std::uint64_t bytes) {
  const sc_core::sc_time now = sc_core::sc_time_stamp(), ser = link.serialization(bytes);
  link.record(now, bytes);
  free_at = now + ser;
  started();
  wake(ser);
  return ser + link.latency();
}

void Arbiter::release(Slots& slots) {
  if (slots.freeing_++ == 0) freeing_.push_back(&slots);
}

void Arbiter::settle() {
  if (wake_.default_event().triggered()) woken_ = true;
  // Other processes still run at this instant: decide after them.
  if (sc_core::sc_pending_activity_at_current_time()) {
    again_.notify(sc_core::SC_ZERO_TIME);
    return;
  }
  // The last round's frees count from this one.
  for (Slots* s : freeing_) {
    s->held_ -= s->freeing_;
    s->freeing_ = 0;
  }
  const bool freed = !freeing_.empty();
  freeing_.clear();
  // A round after a wake, and again while rounds start or free something.
  if (!woken_ && !freed && !progress_) return;
  woken_ = progress_ = false;
  // Last joined first, the order the kernel ran the resources' processes in when each was one: the
  // decisions do not depend on it, but a buffer's high-water mark within an instant does.
  for (auto r = resources_.rbegin(); r != resources_.rend(); ++r) (*r)->decide();
  again_.notify(sc_core::SC_ZERO_TIME);  // the next round if this one moved anything
}

RoundResource::RoundResource(Arbiter* arbiter) : arbiter_(arbiter) {
  if (arbiter_) arbiter_->resources_.push_back(this);
}

RoundResource::~RoundResource() {
  if (!arbiter_) return;
  auto& rs = arbiter_->resources_;
  rs.erase(std::find(rs.begin(), rs.end(), this));
}

}  // namespace we::model
