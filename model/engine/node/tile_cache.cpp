// The tile-cache port's process.
#include "model/engine/node/tile_cache.hpp"

namespace we::model {

TileCache::TileCache(sc_core::sc_module_name name, const EngineParams& p, Arbiter* arbiter)
    : sc_module(name),
      port_(p.tile_cache_bandwidth, sc_core::SC_ZERO_TIME),
      capacity_tiles_(p.tile_cache_tiles),
      tile_bytes_(p.tile_bytes),
      arbiter_(arbiter) {
  if (arbiter_) {
    SC_HAS_PROCESS(TileCache);
    SC_METHOD(decide);
    sensitive << arbiter_->round();
    dont_initialize();
  }
}

void TileCache::request(const Request& r) {
  requests_.insert(r);
  port_.queued(requests_.size());
  arbiter_->wake(r.at - sc_core::sc_time_stamp());
}

void TileCache::decide() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  if (!requests_.empty() && !(free_at_ > now) && !(requests_.begin()->at > now)) {
    const Request r = *requests_.begin();
    requests_.erase(requests_.begin());
    port_.queued(requests_.size());
    served_(r, now + arbiter_->start(port_, free_at_, tile_bytes_));
  }
  if (port_.traced()) {
    int present = 0;
    for (auto it = requests_.begin(); it != requests_.end() && !(it->at > now); ++it) ++present;
    port_.waiting(present);
  }
}

}  // namespace we::model
