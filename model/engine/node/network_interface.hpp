// A node's network interface (paper 2.4): its ring stop's device. It takes in the host's bins (the
// node's work list, a region job at a time), tiles (writing them to the tile cache and noting when
// each is there), serves the host's forward requests by reading
// a tile from its cache and sending it to a peer, and sends finished pixels to the frame buffer.
#pragma once

#include <map>
#include <systemc>
#include <tlm>
#include <unordered_map>
#include <utility>

#include "model/contract/ids.hpp"
#include "model/engine/interconnect/ring.hpp"
#include "model/engine/node/tile_cache.hpp"

namespace we::model {

// `in` (from_ring) takes what the ring delivers to the node's stop.
class NetworkInterface : public RingDevice<NetworkInterface> {
 public:
  NetworkInterface(sc_core::sc_module_name name, int stop, std::uint64_t tile_bytes, TileCache& cache, bool contended);

  // When `tile` is (or will be, its write under way) in the tile cache; false if not yet known this frame.
  bool arrival(contract::TileId tile, sc_core::sc_time& at) const;
  // When the bin of the frame's `job`-th region job arrived; false if it has not yet.
  bool bin_arrival(std::size_t job, sc_core::sc_time& at) const;
  // Notified when a tile's arrival or a bin becomes known.
  const sc_core::sc_event& tile_arrived() const { return arrived_event_; }
  void new_frame() {
    arrived_.clear();
    bins_.clear();
  }

  // Sends `bytes` to ring stop `dst` with the given route; `delay` in and out as in b_transport.
  void send(RingRoute route, unsigned bytes, sc_core::sc_time& delay);

  int stop() const { return stop_; }

  // The tile-cache port's answers: a tile is in the cache at `at`; a forward's read ends at `at`
  // and the tile goes on to stop `to`.
  void written(contract::TileId tile, const sc_core::sc_time& at);
  void forward(contract::TileId tile, int to, const sc_core::sc_time& at);

 private:
  friend RingDevice<NetworkInterface>;
  void b_transport(tlm::tlm_generic_payload& trans, sc_core::sc_time& delay);
  // At `lt`: sends the forwards whose reads have ended by now.
  void send_forwards();

  int stop_;
  std::uint64_t tile_bytes_;
  TileCache& cache_;
  bool contended_;
  int frame_ = 0;
  std::unordered_map<contract::TileId, sc_core::sc_time> arrived_;
  std::unordered_map<std::size_t, sc_core::sc_time> bins_;
  sc_core::sc_event arrived_event_;
  // At `lt`, forwarded tiles wait here until their read ends, so that their hops and the peer's
  // write are charged when the kernel is there and see the transfers made meanwhile.
  std::multimap<sc_core::sc_time, std::pair<contract::TileId, int>> forwards_;
  sc_core::sc_event_queue forward_due_;
};

}  // namespace we::model
