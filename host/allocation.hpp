// Region-to-node allocation policies (paper 3.2, 3.3, 4), chosen by name from host.allocation.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "host/ids.hpp"
#include "model/config/config.hpp"

namespace we::host {

// The allocator's view of a frame: the predicted cost of every region (warp-array cycles), and
// last frame's assignment (empty on the first frame).
struct AllocationInput {
  std::vector<double> region_cycles;
  std::vector<NodeId> previous;
  int nodes = 1;
};

class Allocator {
 public:
  virtual ~Allocator() = default;
  virtual const char* name() const = 0;
  // The node of every region.
  virtual std::vector<NodeId> allocate(const AllocationInput& in) = 0;
};

// static | greedy | quasi_static; throws std::invalid_argument for another name.
std::unique_ptr<Allocator> make_allocator(const std::string& name, const config::Config& cfg);

// Predicted busiest / least busy node, by cycles (nodes with nothing count as 0: then +inf,
// unless every node is idle, then 1).
double predicted_imbalance(const std::vector<double>& region_cycles, const std::vector<NodeId>& node_of, int nodes);

std::vector<double> node_loads(const std::vector<double>& region_cycles, const std::vector<NodeId>& node_of, int nodes);

}  // namespace we::host
