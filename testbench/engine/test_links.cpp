// Links and the ring against their closed forms: idle latency, saturated bandwidth.
#include <catch2/catch.hpp>

#include "model/engine/interconnect/agp_link.hpp"
#include "model/engine/interconnect/ring.hpp"

using namespace we::model;
using sc_core::SC_NS;
using sc_core::SC_SEC;
using sc_core::sc_time;

namespace {

// Records when each message reaches the stop's device.
struct Sink : sc_core::sc_module {
  tlm_utils::simple_target_socket<Sink> in;
  std::vector<sc_time> arrivals;
  explicit Sink(sc_core::sc_module_name n) : sc_module(n), in("in") {
    in.register_b_transport(this, &Sink::b_transport);
  }
  void b_transport(tlm::tlm_generic_payload& t, sc_time& delay) {
    arrivals.push_back(sc_core::sc_time_stamp() + delay);
    t.set_response_status(tlm::TLM_OK_RESPONSE);
  }
};

struct Source : sc_core::sc_module {
  tlm_utils::simple_initiator_socket<Source> out;
  std::vector<std::pair<int, unsigned>> sends;  // (destination stop, bytes), all offered at time 0
  explicit Source(sc_core::sc_module_name n) : sc_module(n), out("out") {
    SC_HAS_PROCESS(Source);
    SC_THREAD(run);
  }
  void run() {
    for (auto [dst, bytes] : sends) {
      RingRoute r;
      r.src = 0;
      r.dst = dst;
      sc_time delay = sc_core::SC_ZERO_TIME;
      send_on_ring(out.operator->(), r, bytes, delay);
    }
  }
};

// Messages from a source through a fast AGP link (1 TB/s, no latency) into stop 0 of a ring of
// 1 GB/s links with 10 ns hops.
struct RingBench {
  Arbiter* arbiter;
  Ring ring;
  AgpLink agp;
  Source src{"src"};
  std::vector<std::unique_ptr<Sink>> sinks;
  RingBench(int stops, bool contended)
      : arbiter(contended ? &Arbiter::shared() : nullptr),
        ring("ring", stops, 1e9, sc_time(10, SC_NS), arbiter, 8),
        agp("agp", LinkTiming(1e12, sc_core::SC_ZERO_TIME), arbiter, &ring.stop(0).injection_slots()) {
    src.out.bind(agp.in);
    agp.to_ring.bind(ring.stop(0).inject);
    for (int i = 0; i < stops; ++i) {
      sinks.push_back(std::make_unique<Sink>(("sink_" + std::to_string(i)).c_str()));
      ring.stop(i).eject.bind(sinks.back()->in);
    }
  }
};

}  // namespace

TEST_CASE("ring: an idle ring delivers in hops x (serialization + hop latency): store and forward", "[engine][ring]") {
  RingBench b(6, false);
  b.src.sends = {{3, 0}, {5, 0}, {1, 1000}, {4, 1000}};
  sc_core::sc_start();
  REQUIRE(b.sinks[3]->arrivals.size() == 1);
  const sc_time agp(1000 / 1e12, SC_SEC), hop = sc_time(10, SC_NS) + sc_time(1000 / 1e9, SC_SEC);  // 1 us at 1 GB/s
  CHECK(b.sinks[3]->arrivals[0] == sc_time(30, SC_NS));
  CHECK(b.sinks[5]->arrivals[0] == sc_time(50, SC_NS));
  CHECK(b.sinks[1]->arrivals[0] == agp + hop);
  CHECK(b.sinks[4]->arrivals[0] == agp + 4 * hop);  // every hop serializes the whole message
  CHECK(b.ring.hops(4, 1) == 3);
}

TEST_CASE("ring: a saturated link moves exactly its bandwidth under contention", "[engine][ring]") {
  RingBench b(4, true);
  for (int i = 0; i < 100; ++i) b.src.sends.push_back({2, 2048});
  sc_core::sc_start();
  REQUIRE(b.sinks[2]->arrivals.size() == 100);
  // Back to back: the k-th tail arrives k serializations after the first, so 99 x 2048 bytes took
  // exactly 99 x 2048 / bandwidth between the first and last arrival.
  const double span = (b.sinks[2]->arrivals.back() - b.sinks[2]->arrivals.front()).to_seconds();
  CHECK(99 * 2048 / span == Approx(1e9).epsilon(1e-6));
  CHECK(b.ring.stop(0).link().bytes() == 100 * 2048);
}

TEST_CASE("ring: without contention every transfer sees an idle link", "[engine][ring]") {
  RingBench b(4, false);
  for (int i = 0; i < 10; ++i) b.src.sends.push_back({2, 2048});
  sc_core::sc_start();
  for (const auto& t : b.sinks[2]->arrivals) CHECK(t == b.sinks[2]->arrivals.front());
}
