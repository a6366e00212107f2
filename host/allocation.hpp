// Region-to-node allocation policies (paper 3.2, 3.3, 4), chosen by name from host.allocation.
// `split` is the paper's future work: only the bottleneck regions are cut, into quadrants.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "model/config/config.hpp"
#include "model/contract/ids.hpp"

namespace we::host {

// The allocator's view of a frame: the predicted cost of every region (warp-array cycles), and
// last frame's assignment (empty on the first frame).
struct AllocationInput {
  std::vector<double> region_cycles;
  std::vector<contract::NodeId> previous;
  int nodes = 1;
  // Each region's cycles were it cut into quadrants (top-left, top-right, bottom-left, bottom-right;
  // a tile meeting two quadrants counts in both): what `split` may do; empty when not given.
  std::vector<std::array<double, 4>> quadrant_cycles;
};

// What one node renders as one piece: a whole region (quadrant -1) or one quadrant of it.
struct WorkUnit {
  contract::RegionId region;
  int quadrant = -1;
  contract::NodeId node;
  double cycles = 0;
};

class Allocator {
 public:
  virtual ~Allocator() = default;
  virtual const char* name() const = 0;
  // The node of every region (for a policy that splits: of each region's first piece).
  virtual std::vector<contract::NodeId> allocate(const AllocationInput& in) = 0;
  // The frame's pieces, every region once whole or as its four quadrants, in region order. All but
  // `split` render every region whole on its allocate() node.
  virtual std::vector<WorkUnit> allocate_units(const AllocationInput& in);
};

// static | greedy | quasi_static | split; throws std::invalid_argument for another name.
std::unique_ptr<Allocator> make_allocator(const std::string& name, const config::Config& cfg);

// Predicted busiest / least busy node, by cycles (nodes with nothing count as 0: then +inf,
// unless every node is idle, then 1).
double predicted_imbalance(const std::vector<double>& region_cycles, const std::vector<contract::NodeId>& node_of,
                           int nodes);

std::vector<double> node_loads(const std::vector<double>& region_cycles, const std::vector<contract::NodeId>& node_of,
                               int nodes);

// The same for pieces.
double predicted_imbalance(const std::vector<WorkUnit>& units, int nodes);

}  // namespace we::host
