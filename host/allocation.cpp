// The allocation policies: each is a few lines, and each keeps ties deterministic (lowest index).
#include "host/allocation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace we::host {
namespace {

// Regions dealt out in row-major order, round robin: the paper's interleaved pattern (VGA 6x4
// regions over 4 nodes), which spreads neighbouring regions, and so clumps, over nodes.
class StaticInterleaved final : public Allocator {
 public:
  const char* name() const override { return "static"; }
  std::vector<contract::NodeId> allocate(const AllocationInput& in) override {
    std::vector<contract::NodeId> out(in.region_cycles.size());
    for (std::size_t r = 0; r < out.size(); ++r) out[r] = contract::NodeId(static_cast<int>(r % in.nodes));
    return out;
  }
};

// The hottest remaining piece to the least busy node, ties to the lowest index; returns the
// busiest node's load.
double greedy_assign(const std::vector<double>& cycles, int nodes, std::vector<contract::NodeId>& out) {
  std::vector<std::size_t> order(cycles.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cycles[a] > cycles[b]; });
  std::vector<double> load(static_cast<std::size_t>(nodes), 0.0);
  out.assign(order.size(), contract::NodeId(0));
  for (std::size_t r : order) {
    const auto n = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    out[r] = contract::NodeId(static_cast<int>(n));
    load[n] += cycles[r];
  }
  return load.empty() ? 0.0 : *std::max_element(load.begin(), load.end());
}

// Each frame the hottest remaining region goes to the least busy node (paper 3.3).
class Greedy final : public Allocator {
 public:
  const char* name() const override { return "greedy"; }
  std::vector<contract::NodeId> allocate(const AllocationInput& in) override {
    std::vector<contract::NodeId> out;
    greedy_assign(in.region_cycles, in.nodes, out);
    return out;
  }
};

// Greedy, then, while it lowers the busiest node's load, the costliest whole region of the busiest
// node is cut into its quadrants and the pieces dealt out greedily again. A region costs more cut
// (tiles meeting two quadrants are warped twice), so only bottlenecks are worth cutting; the rest
// stay whole and keep the overlap factor down.
class Split final : public Allocator {
 public:
  const char* name() const override { return "split"; }
  std::vector<contract::NodeId> allocate(const AllocationInput& in) override {
    std::vector<contract::NodeId> first(in.region_cycles.size());
    for (const WorkUnit& u : allocate_units(in))
      if (u.quadrant <= 0) first[static_cast<std::size_t>(u.region.value)] = u.node;
    return first;
  }
  std::vector<WorkUnit> allocate_units(const AllocationInput& in) override {
    const std::size_t regions = in.region_cycles.size();
    std::vector<bool> cut(regions, false);
    auto pieces = [&] {
      std::vector<WorkUnit> units;
      for (std::size_t r = 0; r < regions; ++r) {
        if (!cut[r])
          units.push_back({contract::RegionId(static_cast<int>(r)), -1, contract::NodeId(0), in.region_cycles[r]});
        else
          for (int q = 0; q < 4; ++q)
            units.push_back({contract::RegionId(static_cast<int>(r)), q, contract::NodeId(0),
                             in.quadrant_cycles[r][static_cast<std::size_t>(q)]});
      }
      return units;
    };
    auto assign = [&](std::vector<WorkUnit>& units) {
      std::vector<double> cycles;
      for (const auto& u : units) cycles.push_back(u.cycles);
      std::vector<contract::NodeId> node;
      const double peak = greedy_assign(cycles, in.nodes, node);
      for (std::size_t k = 0; k < units.size(); ++k) units[k].node = node[k];
      return peak;
    };
    std::vector<WorkUnit> best = pieces();
    double peak = assign(best);
    if (in.quadrant_cycles.size() != regions) return best;
    for (std::size_t round = 0; round < regions; ++round) {
      std::vector<double> load(static_cast<std::size_t>(in.nodes), 0.0);
      for (const auto& u : best) load[static_cast<std::size_t>(u.node.value)] += u.cycles;
      const int hi = static_cast<int>(std::max_element(load.begin(), load.end()) - load.begin());
      std::size_t bottleneck = regions;
      for (const auto& u : best)
        if (u.node.value == hi && u.quadrant < 0 && (bottleneck == regions || u.cycles > in.region_cycles[bottleneck]))
          bottleneck = static_cast<std::size_t>(u.region.value);
      if (bottleneck == regions) break;
      cut[bottleneck] = true;
      std::vector<WorkUnit> trial = pieces();
      const double trial_peak = assign(trial);
      if (!(trial_peak < peak)) break;  // cutting no longer helps: the last cut is undone
      best = std::move(trial);
      peak = trial_peak;
    }
    return best;
  }
};

// Keeps last frame's assignment, so tiles stay in the caches that hold them, and moves regions
// only while the predicted imbalance exceeds the bound: each move takes the region from the
// busiest node that best evens it with the least busy one.
class QuasiStatic final : public Allocator {
 public:
  explicit QuasiStatic(double bound) : bound_(bound) {}
  const char* name() const override { return "quasi_static"; }
  std::vector<contract::NodeId> allocate(const AllocationInput& in) override {
    std::vector<contract::NodeId> out =
        in.previous.size() == in.region_cycles.size() ? in.previous : StaticInterleaved().allocate(in);
    for (auto& n : out)
      if (n.value >= in.nodes) n = contract::NodeId(n.value % in.nodes);  // the node count changed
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
      out[best] = contract::NodeId(lo);
    }
    return out;
  }

 private:
  double bound_;
};

}  // namespace

std::vector<WorkUnit> Allocator::allocate_units(const AllocationInput& in) {
  const std::vector<contract::NodeId> node = allocate(in);
  std::vector<WorkUnit> units;
  for (std::size_t r = 0; r < node.size(); ++r)
    units.push_back({contract::RegionId(static_cast<int>(r)), -1, node[r], in.region_cycles[r]});
  return units;
}

double predicted_imbalance(const std::vector<WorkUnit>& units, int nodes) {
  std::vector<double> cycles;
  std::vector<contract::NodeId> node;
  for (const auto& u : units) cycles.push_back(u.cycles), node.push_back(u.node);
  return predicted_imbalance(cycles, node, nodes);
}

std::vector<double> node_loads(const std::vector<double>& region_cycles, const std::vector<contract::NodeId>& node_of,
                               int nodes) {
  std::vector<double> load(static_cast<std::size_t>(nodes), 0.0);
  for (std::size_t r = 0; r < region_cycles.size(); ++r)
    load[static_cast<std::size_t>(node_of[r].value)] += region_cycles[r];
  return load;
}

double predicted_imbalance(const std::vector<double>& region_cycles, const std::vector<contract::NodeId>& node_of,
                           int nodes) {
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
  if (name == "split") return std::make_unique<Split>();
  throw std::invalid_argument(fmt::format("host.allocation: '{}' is not an allocation policy", name));
}

}  // namespace we::host
