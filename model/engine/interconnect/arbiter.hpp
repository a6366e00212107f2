// The same-instant rule of `at` (timing.md): everything that happens at an instant happens first
// (arrivals, completions, the processes' reactions); then every shared resource (AGP, each ring
// link, each tile-cache port) decides in rounds. In a round every resource sees the buffers as they
// were when the round began, except what it reserves itself: a slot freed in a round is free from
// the next one. So the outcome does not depend on the order the resources decide in, and an
// independent simulator can reproduce it; the arbiter calls them in the order they joined, from its
// own process, rather than waking a process of each (most have nothing to do in most rounds, and a
// kernel's process switch costs more than the call).
#pragma once

#include <cstdint>
#include <systemc>
#include <vector>

#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

// A buffer's slots, as the round rule sees them: reservations count at once, frees from the next round.
class Slots {
 public:
  explicit Slots(std::uint64_t depth) : depth_(depth) {}
  std::uint64_t free() const { return depth_ - held_; }
  void reserve() {
    ++held_;
    if (held_ > high_water_) high_water_ = held_;
  }
  std::uint64_t held() const { return held_; }
  std::uint64_t high_water() const { return high_water_; }  // the most slots held at once

 private:
  friend class Arbiter;
  std::uint64_t depth_, held_ = 0, freeing_ = 0, high_water_ = 0;
};

// How many of the time-ordered queues' entries (anything with an `at`) are present at `now`: what a
// resource's traced `waiting` shows.
template <class... Queues>
int present_count(const sc_core::sc_time& now, const Queues&... queues) {
  int n = 0;
  const auto count = [&](const auto& q) {
    for (auto it = q.begin(); it != q.end() && !(it->at > now); ++it) ++n;
  };
  (count(queues), ...);
  return n;
}

class RoundResource;

class Arbiter : public sc_core::sc_module {
 public:
  // The simulation's arbiter, made on first use (during elaboration): one a kernel, since each
  // would wait for the others' activity to end, and the rule is about the instant, not one engine.
  static Arbiter& shared();

  // Something may start `delay` from now (a message becomes present, a resource becomes idle, a
  // request is made): decide then, after that instant's other activity.
  void wake(const sc_core::sc_time& delay = sc_core::SC_ZERO_TIME) { wake_.notify(delay); }
  // A resource that starts something in its round calls started().
  void started() { progress_ = true; }
  // A resource starts moving `bytes` over `link` now: recorded, busy until `free_at`, a round due
  // then; returns when the last byte reaches the far end, from now.
  sc_core::sc_time start(LinkTiming& link, sc_core::sc_time& free_at, std::uint64_t bytes);
  // A slot of `slots` is freed: free from the next round.
  void release(Slots& slots);

 private:
  friend class RoundResource;
  explicit Arbiter(sc_core::sc_module_name name);
  void settle();
  sc_core::sc_event_queue wake_;
  sc_core::sc_event again_;
  std::vector<Slots*> freeing_;
  std::vector<RoundResource*> resources_;  // in the order they joined
  bool woken_ = false, progress_ = false;
};

// A shared resource that decides in the arbiter's rounds (the AGP link, each ring link, each
// tile-cache port): it joins the arbiter as it is made and leaves it as it goes.
class RoundResource {
 public:
  RoundResource(const RoundResource&) = delete;
  RoundResource& operator=(const RoundResource&) = delete;
  // This round's decision: start what it can, at sc_time_stamp().
  virtual void decide() = 0;

 protected:
  explicit RoundResource(Arbiter* arbiter);  // null: no rounds (`lt`)
  ~RoundResource();

 private:
  Arbiter* arbiter_;
};

}  // namespace we::model
