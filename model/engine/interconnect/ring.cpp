// Ring stops: hops, buffers and each link's sending process.
#include "model/engine/interconnect/ring.hpp"

#include <string>

namespace we::model {

RingPayload::RingPayload(const RingRoute& r, unsigned bytes) : route(r) {
  trans.set_command(tlm::TLM_WRITE_COMMAND);
  trans.set_address(static_cast<sc_dt::uint64>(r.dst));
  trans.set_data_ptr(nullptr);
  trans.set_data_length(bytes);
  trans.set_streaming_width(bytes);
  trans.set_response_status(tlm::TLM_INCOMPLETE_RESPONSE);
  trans.set_extension(&route);
}

void send_on_ring(tlm::tlm_fw_transport_if<>* socket, const RingRoute& route, unsigned bytes, sc_core::sc_time& delay) {
  RingPayload p(route, bytes);
  socket->b_transport(p.trans, delay);
}

namespace {
const RingRoute& route_of(const tlm::tlm_generic_payload& trans) {
  RingRoute* r = nullptr;
  trans.get_extension(r);
  sc_assert(r != nullptr);
  return *r;
}
}  // namespace

RingStop::RingStop(sc_core::sc_module_name name, int index, const LinkTiming& link, Arbiter* arbiter, int depth)
    : sc_module(name),
      RoundResource(arbiter),
      upstream("upstream"),
      downstream("downstream"),
      inject("inject"),
      eject("eject"),
      index_(index),
      link_(link),
      arbiter_(arbiter),
      transit_slots_(static_cast<std::uint64_t>(depth)),
      injection_slots_(static_cast<std::uint64_t>(depth)) {
  upstream.register_b_transport(this, &RingStop::from_upstream);
  inject.register_b_transport(this, &RingStop::from_device);
}

void RingStop::from_upstream(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (route_of(trans).dst == index_) {
    eject->b_transport(trans, delay);
    return;
  }
  if (arbiter_)
    hold(transit_, trans, delay);  // its slot was reserved when the hop started
  else
    hop(trans, delay);
}

void RingStop::from_device(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  trans.set_response_status(tlm::TLM_OK_RESPONSE);
  if (!arbiter_) {
    hop(trans, delay);
    return;
  }
  // A slot was reserved by the feeder (AGP, the port) when the transfer into it began; pixels hold none.
  hold(injection_, trans, delay);
}

void RingStop::hold(std::multiset<BufferedMessage>& buffer, const tlm::tlm_generic_payload& trans,
                    const sc_core::sc_time& delay) {
  buffer.insert({sc_core::sc_time_stamp() + delay, route_of(trans), trans.get_data_length()});
  link_.queued(transit_.size() + injection_.size());
  arbiter_->wake(delay);
}

void RingStop::decide() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const auto can_go = [&](const std::multiset<BufferedMessage>& buffer, std::uint64_t slots_needed) {
    if (buffer.empty() || buffer.begin()->at > now) return false;
    return buffer.begin()->route.dst == next_->index_ || next_->transit_slots_.free() >= slots_needed;
  };
  if (!(free_at_ > now)) {
    if (can_go(transit_, 1))
      send(transit_, transit_slots_);
    else if (can_go(injection_, 2))
      send(injection_, injection_slots_);
  }
  if (link_.traced()) link_.waiting(present_count(now, transit_, injection_));
}

void RingStop::send(std::multiset<BufferedMessage>& buffer, Slots& slots) {
  const BufferedMessage m = *buffer.begin();
  buffer.erase(buffer.begin());
  link_.queued(transit_.size() + injection_.size());
  if (&buffer == &injection_ && m.route.message == RingMessage::pixels)
    pixels_left_();  // the reconstruction buffer that held them is free
  else
    arbiter_->release(slots);
  if (m.route.dst != next_->index_) next_->transit_slots_.reserve();
  sc_core::sc_time delay = arbiter_->start(link_, free_at_, m.bytes);
  send_on_ring(downstream.operator->(), m.route, m.bytes, delay);
}

void RingStop::hop(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay) {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  delay = link_.transfer(now + delay, trans.get_data_length()) - now;
  downstream->b_transport(trans, delay);
}

Ring::Ring(sc_core::sc_module_name name, int stops, double bandwidth_bytes_per_s, sc_core::sc_time hop_latency,
           Arbiter* arbiter, int buffer_depth)
    : sc_module(name) {
  for (int i = 0; i < stops; ++i)
    stops_.push_back(std::make_unique<RingStop>(("stop_" + std::to_string(i)).c_str(), i,
                                                LinkTiming(bandwidth_bytes_per_s, hop_latency), arbiter, buffer_depth));
  for (int i = 0; i < stops; ++i) {
    stops_[static_cast<std::size_t>(i)]->downstream.bind(stop((i + 1) % stops).upstream);
    stops_[static_cast<std::size_t>(i)]->set_next(&stop((i + 1) % stops));
  }
}

}  // namespace we::model
