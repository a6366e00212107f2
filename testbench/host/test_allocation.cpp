// Region-to-node allocation policies.
#include <catch2/catch.hpp>
#include <random>

#include "host/allocation.hpp"

using namespace we::host;
using namespace we::contract;
using we::config::Config;

namespace {
std::vector<int> counts(const std::vector<NodeId>& a, int nodes) {
  std::vector<int> c(static_cast<std::size_t>(nodes), 0);
  for (auto n : a) ++c[static_cast<std::size_t>(n.value)];
  return c;
}
std::size_t moved(const std::vector<NodeId>& a, const std::vector<NodeId>& b) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m += a[i] != b[i];
  return m;
}
}  // namespace

TEST_CASE("allocation: static interleaves the 24 VGA regions 6 to a node", "[host][allocation]") {
  auto a = make_allocator("static", Config());
  const auto out = a->allocate({std::vector<double>(24, 1.0), {}, 4, {}});
  CHECK(counts(out, 4) == std::vector<int>{6, 6, 6, 6});
  CHECK(out[0] != out[1]);  // neighbours on different nodes
  CHECK(out[0] != out[6]);  // the region below too (6 columns, 4 nodes)
}

TEST_CASE("allocation: greedy gives the hottest region to the least busy node", "[host][allocation]") {
  auto a = make_allocator("greedy", Config());
  const std::vector<double> cost = {10, 1, 1, 1, 7, 3};
  const auto out = a->allocate({cost, {}, 2, {}});
  // 10 -> n0; 7 -> n1; 3 -> n1 (10, 10); the 1s go n0 (a tie goes to the lowest), n1, n0: 12 and 11.
  const auto load = node_loads(cost, out, 2);
  CHECK(std::max(load[0], load[1]) == 12);
  CHECK(out[0] != out[4]);
}

TEST_CASE("allocation: greedy balances a clumped load far better than static", "[host][allocation]") {
  std::mt19937 rng(3);
  std::vector<double> cost(24);
  for (std::size_t i = 0; i < cost.size(); ++i) cost[i] = (i % 6 < 2 ? 50.0 : 5.0) + rng() % 5;  // a hot column pair
  const Config cfg;
  const auto st = make_allocator("static", cfg)->allocate({cost, {}, 4, {}});
  const auto gr = make_allocator("greedy", cfg)->allocate({cost, {}, 4, {}});
  CHECK(predicted_imbalance(cost, gr, 4) < predicted_imbalance(cost, st, 4));
  CHECK(predicted_imbalance(cost, gr, 4) < 1.2);
}

TEST_CASE("allocation: quasi-static keeps last frame's assignment until the bound is passed", "[host][allocation]") {
  Config cfg;
  cfg.set("host.imbalance_bound=1.3");
  auto q = make_allocator("quasi_static", cfg);
  const std::vector<double> even(24, 10.0);
  const auto first = q->allocate({even, {}, 4, {}});
  CHECK(counts(first, 4) == std::vector<int>{6, 6, 6, 6});
  // A small change stays under the bound: nothing moves.
  std::vector<double> small = even;
  small[0] = 14;
  CHECK(moved(q->allocate({small, first, 4, {}}), first) == 0);
  // A clump past the bound: few regions move, and the imbalance ends under the bound.
  std::vector<double> clump = even;
  for (std::size_t r = 0; r < 24; r += 4) clump[r] = 30;  // all on node 0 under static
  const auto after = q->allocate({clump, first, 4, {}});
  CHECK(predicted_imbalance(clump, first, 4) > 1.3);
  CHECK(predicted_imbalance(clump, after, 4) <= 1.3);
  CHECK(moved(after, first) <= 4);
}

TEST_CASE("allocation: more nodes than regions leaves the spares idle", "[host][allocation]") {
  for (const char* policy : {"static", "greedy", "quasi_static", "split"}) {
    INFO(policy);
    const auto out = make_allocator(policy, Config())->allocate({std::vector<double>(6, 1.0), {}, 128, {}});
    const auto c = counts(out, 128);
    CHECK(std::count(c.begin(), c.end(), 1) == 6);
  }
  CHECK_THROWS_WITH(make_allocator("round_robin", Config()), Catch::Contains("not an allocation policy"));
}

TEST_CASE("allocation: split cuts only the bottleneck region and lowers the imbalance", "[host][allocation]") {
  // 24 regions over 4 nodes, one region holding most of the work (a close object); cut into
  // quadrants it costs 10% more (tiles on the quadrant edges are warped twice).
  AllocationInput in;
  in.nodes = 4;
  in.region_cycles.assign(24, 10.0);
  in.region_cycles[7] = 400;
  for (std::size_t r = 0; r < 24; ++r) {
    const double q = in.region_cycles[r] * 1.1 / 4;
    in.quadrant_cycles.push_back({q, q, q, q});
  }
  const Config cfg;
  auto split = make_allocator("split", cfg);
  const auto units = split->allocate_units(in);
  const double st = predicted_imbalance(in.region_cycles, make_allocator("static", cfg)->allocate(in), 4);
  const double gr = predicted_imbalance(in.region_cycles, make_allocator("greedy", cfg)->allocate(in), 4);
  const double sp = predicted_imbalance(units, 4);
  INFO("static " << st << ", greedy " << gr << ", split " << sp);
  CHECK(sp < gr);
  CHECK(gr < st);
  // The closed form: 400 x 1.1 in four quarters of 110 and 23 x 10 over four nodes -> loads 167.5 each
  // at best; greedy's lowest is 110 + 50 = 160 against 110 + 60 = 170.
  CHECK(sp <= 170.0 / 160.0 + 1e-9);
  std::size_t quarters = 0;
  for (const auto& u : units) {
    if (u.quadrant >= 0) CHECK(u.region == RegionId(7));
    quarters += u.quadrant >= 0;
  }
  CHECK(quarters == 4);
  CHECK(units.size() == 27);
  // Deterministic: the same input gives the same pieces on the same nodes.
  const auto again = make_allocator("split", cfg)->allocate_units(in);
  REQUIRE(again.size() == units.size());
  for (std::size_t k = 0; k < units.size(); ++k) {
    CHECK(again[k].region == units[k].region);
    CHECK(again[k].quadrant == units[k].quadrant);
    CHECK(again[k].node == units[k].node);
  }
  // An even load is never cut: cutting only adds work.
  AllocationInput even = in;
  even.region_cycles.assign(24, 10.0);
  for (auto& q : even.quadrant_cycles) q = {2.75, 2.75, 2.75, 2.75};
  for (const auto& u : split->allocate_units(even)) CHECK(u.quadrant == -1);
}
