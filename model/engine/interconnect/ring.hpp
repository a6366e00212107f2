// The WarpEngine's ring (paper 2.4, Fig. 3): TLM-2.0 stops, one a device (stop 0 the host port,
// 1..N the nodes, N+1 the frame buffer), each link one way to the next stop. A transaction carries
// a RingRoute extension naming its source and destination stop; each hop is a transaction of its
// own (b_transport from one stop to the next, its delay the hop's serialization and latency: store
// and forward), and the destination hands it to its device.
// At `at` (timing.md) each stop holds a transit buffer of `buffer_depth` messages (what came from the
// previous stop and goes on) and an injection buffer of as many (its device's messages: a full ring
// holds AGP and a node's forwards; a node's pixel messages hold no slot, its reconstruction buffer
// holds each until it has left), and its link is a process that sends whenever it is idle: the
// transit head first when the next stop's transit buffer has a slot, else the injection head when
// it has two (the bubble rule, which keeps the ring free of deadlock). A slot is reserved when the
// hop starts, so a full stop holds the link that feeds it. At `lt` every hop sees an idle link.
#pragma once

#include <tlm_utils/simple_initiator_socket.h>
#include <tlm_utils/simple_target_socket.h>

#include <functional>
#include <memory>
#include <set>
#include <systemc>
#include <tlm>
#include <tuple>
#include <vector>

#include "model/contract/ids.hpp"
#include "model/engine/interconnect/arbiter.hpp"
#include "model/engine/interconnect/link_timing.hpp"

namespace we::model {

// In this order at equal times (timing.md's message keys).
enum class RingMessage : std::uint8_t { tile, forward_request, bin, pixels };

struct RingRoute : tlm::tlm_extension<RingRoute> {
  int src = 0, dst = 0;
  RingMessage message = RingMessage::tile;
  contract::TileId tile;  // tile and forward_request
  int forward_to = 0;     // forward_request: the stop the tile goes to
  int region = 0;         // pixels: the region; bin: the region job's index in the node's job
  int frame = 0;

  tlm::tlm_extension_base* clone() const override { return new RingRoute(*this); }
  void copy_from(const tlm::tlm_extension_base& other) override { *this = static_cast<const RingRoute&>(other); }
};

// One ring message as a TLM payload (no data is carried: the model times bytes, it does not copy
// them); the extension lives as long as the payload.
struct RingPayload {
  tlm::tlm_generic_payload trans;
  RingRoute route;
  RingPayload(const RingRoute& r, unsigned bytes);
  ~RingPayload() { trans.clear_extension(&route); }
  RingPayload(const RingPayload&) = delete;
  RingPayload& operator=(const RingPayload&) = delete;
};

// Sends one ring message through `socket`; `delay` in and out as in b_transport.
void send_on_ring(tlm::tlm_fw_transport_if<>* socket, const RingRoute& route, unsigned bytes, sc_core::sc_time& delay);

// A stop's device that takes transactions in at one target socket and sends onto the ring through
// one initiator socket (the AGP link at the host's stop, a node's network interface at its own):
// the two sockets, `in` named as the device names its source, which routes to Device::b_transport.
template <class Device>
class RingDevice : public sc_core::sc_module {
 public:
  tlm_utils::simple_target_socket<Device> in;
  tlm_utils::simple_initiator_socket<Device> to_ring;

 protected:
  RingDevice(sc_core::sc_module_name name, const char* in_name) : sc_module(name), in(in_name), to_ring("to_ring") {
    in.register_b_transport(static_cast<Device*>(this), &Device::b_transport);
  }
  // One ring message sent, as send_on_ring.
  void send(const RingRoute& route, unsigned bytes, sc_core::sc_time& delay) {
    send_on_ring(to_ring.operator->(), route, bytes, delay);
  }
};

// A message in a stop's buffer, present from `at`; buffers keep them in timing.md's order.
struct BufferedMessage {
  sc_core::sc_time at;
  RingRoute route;
  unsigned bytes;
  bool operator<(const BufferedMessage& o) const {
    const auto key = [](const BufferedMessage& m) {
      const bool regional = m.route.message == RingMessage::pixels || m.route.message == RingMessage::bin;
      const std::uint64_t id = regional ? static_cast<std::uint64_t>(m.route.region) : m.route.tile.key();
      return std::make_tuple(m.at.value(), static_cast<int>(m.route.message), id, m.route.dst);
    };
    return key(*this) < key(o);
  }
};

class RingStop : public sc_core::sc_module, private RoundResource {
 public:
  tlm_utils::simple_target_socket<RingStop> upstream;       // from the previous stop
  tlm_utils::simple_initiator_socket<RingStop> downstream;  // to the next stop
  // A device may only send (the host port) or only receive (the frame buffer): both optional.
  tlm_utils::simple_target_socket_optional<RingStop> inject;    // from this stop's device
  tlm_utils::simple_initiator_socket_optional<RingStop> eject;  // to this stop's device

  // `arbiter` only at `at` (null: every hop sees an idle link); `depth` each buffer's slots.
  RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link, Arbiter* arbiter, int depth);
  const LinkTiming& link() const { return link_; }
  LinkTiming& link() { return link_; }
  Slots& transit_slots() { return transit_slots_; }
  Slots& injection_slots() { return injection_slots_; }
  void set_next(RingStop* next) { next_ = next; }
  // Called (at `at`) as the link starts sending a pixel message of this stop's device.
  void on_pixels_left(std::function<void()> left) { pixels_left_ = std::move(left); }

 private:
  void from_upstream(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void from_device(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  void hold(std::multiset<BufferedMessage>& buffer, const tlm::tlm_generic_payload& trans,
            const sc_core::sc_time& delay);
  // The link's round at `at`: sends the next message if it is idle and one may go.
  void decide() override;
  void send(std::multiset<BufferedMessage>& buffer, Slots& slots);
  // An uncontended hop (lt).
  void hop(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  int index_;
  LinkTiming link_;  // the link from this stop to the next
  Arbiter* arbiter_;
  RingStop* next_ = nullptr;
  std::multiset<BufferedMessage> transit_, injection_;
  Slots transit_slots_, injection_slots_;
  std::function<void()> pixels_left_;
  sc_core::sc_time free_at_ = sc_core::SC_ZERO_TIME;  // when the link is next idle
};

class Ring : public sc_core::sc_module {
 public:
  // `stops` stops; each link of `bandwidth` B/s and `hop_latency`; with an arbiter (at `at`) each
  // stop's transit and injection buffers hold `buffer_depth` messages each.
  Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
       Arbiter* arbiter, int buffer_depth);
  RingStop& stop(int i) { return *stops_[static_cast<std::size_t>(i)]; }
  int stops() const { return static_cast<int>(stops_.size()); }
  int hops(int from, int to) const { return (to - from + stops()) % stops(); }

 private:
  std::vector<std::unique_ptr<RingStop>> stops_;
};

}  // namespace we::model
