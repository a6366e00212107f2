// The tile-cache port's process.
#include "model/engine/node/tile_cache.hpp"

namespace we::model {

TileCache::TileCache(sc_core::sc_module_name name, const EngineParams& p, Arbiter* arbiter)
    : sc_module(name),
      RoundResource(arbiter),
      port_(p.tile_cache_bandwidth, sc_core::SC_ZERO_TIME),
      capacity_tiles_(p.tile_cache_tiles),
      tile_bytes_(p.tile_bytes),
      arbiter_(arbiter) {}

void TileCache::request(const Request& r) {
  (r.use == Use::forward ? forwards_ : others_).insert(r);
  port_.queued(forwards_.size() + others_.size());
  arbiter_->wake(r.at - sc_core::sc_time_stamp());
}

void TileCache::decide() {
  const sc_core::sc_time now = sc_core::sc_time_stamp();
  const auto present = [&](const std::multiset<Request>& q) { return !q.empty() && !(q.begin()->at > now); };
  if (!(free_at_ > now)) {
    // The first present request that can start: a forward needs an injection slot for its tile.
    const bool forward =
        present(forwards_) && injection_->free() > 0 && (!present(others_) || *forwards_.begin() < *others_.begin());
    std::multiset<Request>& q = forward ? forwards_ : others_;
    if (present(q)) {
      if (forward) injection_->reserve();
      const Request r = *q.begin();
      q.erase(q.begin());
      port_.queued(forwards_.size() + others_.size());
      served_(r, now + arbiter_->start(port_, free_at_, tile_bytes_));
    }
  }
  if (port_.traced()) port_.waiting(present_count(now, forwards_, others_));
}

}  // namespace we::model
