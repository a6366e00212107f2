// The allocation policies: each is a few lines, and each keeps ties deterministic (lowest index).
#include "host/allocation.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace we::host {
namespace {

// Regions dealt out in row-major order, round robin: the paper's interleaved pattern (VGA 6x4
// regions over 4 nodes), which spreads neighbouring regions, and so clumps, over nodes.
class StaticInterleaved final : public Allocator {
 public:
  const char* name() const override { return "static"; }
  std::vector<NodeId> allocate(const AllocationInput& in) override {
    std::vector<NodeId> out(in.region_cycles.size());
    for (std::size_t r = 0; r < out.size(); ++r) out[r] = NodeId(static_cast<int>(r % in.nodes));
    return out;
  }
};

// Each frame the hottest remaining region goes to the least busy node (paper 3.3).
class Greedy final : public Allocator {
 public:
  const char* name() const override { return "greedy"; }
  std::vector<NodeId> allocate(const AllocationInput& in) override {
    std::vector<std::size_t> order(in.region_cycles.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return in.region_cycles[a] > in.region_cycles[b]; });
    std::vector<double> load(static_cast<std::size_t>(in.nodes), 0.0);
    std::vector<NodeId> out(order.size());
    for (std::size_t r : order) {
      const auto n = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
      out[r] = NodeId(static_cast<int>(n));
      load[n] += in.region_cycles[r];
    }
    return out;
  }
};

// Keeps last frame's assignment, so tiles stay in the caches that hold them, and moves regions
// only while the predicted imbalance exceeds the bound: each move takes the region from the
// busiest node that best evens it with the least busy one.
class QuasiStatic final : public Allocator {
 public:
  explicit QuasiStatic(double bound) : bound_(bound) {}
  const char* name() const override { return "quasi_static"; }
  std::vector<NodeId> allocate(const AllocationInput& in) override {
    std::vector<NodeId> out = in.previous.size() == in.region_cycles.size() ? in.previous : StaticInterleaved().allocate(in);
    for (auto& n : out)
      if (n.value >= in.nodes) n = NodeId(n.value % in.nodes);  // the node count changed
    for (std::size_t moves = 0; moves < in.region_cycles.size(); ++moves) {
      const auto load = node_loads(in.region_cycles, out, in.nodes);
      const auto hi = static_cast<int>(std::max_element(load.begin(), load.end()) - load.begin());
      const auto lo = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      if (load[static_cast<std::size_t>(hi)] <= bound_ * load[static_cast<std::size_t>(lo)]) break;
      // The region whose move leaves the pair most even; stop if no move improves the pair.
      const double gap = load[static_cast<std::size_t>(hi)] - load[static_cast<std::size_t>(lo)];
      std::size_t best = out.size();
      double best_gap = gap;
      for (std::size_t r = 0; r < out.size(); ++r) {
        if (out[r].value != hi) continue;
        const double g = std::abs(gap - 2 * in.region_cycles[r]);
        if (g < best_gap) best_gap = g, best = r;
      }
      if (best == out.size()) break;
      out[best] = NodeId(lo);
    }
    return out;
  }

 private:
  double bound_;
};

}  // namespace

std::vector<double> node_loads(const std::vector<double>& region_cycles, const std::vector<NodeId>& node_of, int nodes) {
  std::vector<double> load(static_cast<std::size_t>(nodes), 0.0);
  for (std::size_t r = 0; r < region_cycles.size(); ++r) load[static_cast<std::size_t>(node_of[r].value)] += region_cycles[r];
  return load;
}

double predicted_imbalance(const std::vector<double>& region_cycles, const std::vector<NodeId>& node_of, int nodes) {
  const auto load = node_loads(region_cycles, node_of, nodes);
  const double hi = *std::max_element(load.begin(), load.end());
  const double lo = *std::min_element(load.begin(), load.end());
  if (hi == 0) return 1.0;
  return lo == 0 ? std::numeric_limits<double>::infinity() : hi / lo;
}

std::unique_ptr<Allocator> make_allocator(const std::string& name, const config::Config& cfg) {
  if (name == "static") return std::make_unique<StaticInterleaved>();
  if (name == "greedy") return std::make_unique<Greedy>();
  if (name == "quasi_static") return std::make_unique<QuasiStatic>(cfg.real("host.imbalance_bound"));
  throw std::invalid_argument(fmt::format("host.allocation: '{}' is not an allocation policy", name));
}

}  // namespace we::host
