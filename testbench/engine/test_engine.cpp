// The engine against the cycle model and the link formulas, frame by frame.
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <sstream>

#include "common/engine_jobs.hpp"
#include "common/process.hpp"
#include "model/engine/warp_engine.hpp"
#include "testbench/cli/run_stats.hpp"

using namespace we::model;
using namespace we::test;  // common/engine_jobs.hpp: configs, frames and what they cost
using we::config::Config;
using we::contract::FrameJob;
using we::contract::RegionId;
using we::contract::TileDelivery;
using we::contract::TileId;
using we::contract::TileJob;
using we::contract::TileSource;

TEST_CASE("engine: a tile costs exactly the cycle model's 2000 + n x 256 cycles at lt", "[engine][cycles]") {
  const auto stats = simulate(engine_config(1, "lt"), {frame({1}, 20, TileSource::cache)});
  REQUIRE(stats.size() == 1);
  const auto& n = stats[0].nodes[0];
  CHECK(n.tiles == 20);
  CHECK(n.warp_s == Approx(20 * kTile).epsilon(1e-12));
  CHECK(n.stall_host_s == Approx(bin_arrival(20, 1)).epsilon(1e-6));  // the node waits for its work list only
  CHECK(n.stall_peer_s == 0);
  // The frame: the region job's bin from the host, 20 tiles, then the region's filter (128 x 128
  // pixels at 1 cycle each) and its 64 KB of pixels over one ring hop to the frame buffer.
  const double expected = bin_arrival(20, 1) + 20 * kTile + region_tail_s(128 * 128);
  CHECK(stats[0].frame_time_s == Approx(expected).epsilon(1e-9));
  CHECK(stats[0].bottleneck == "node_0.warp_array");
}

TEST_CASE("engine: a split region's quadrant filters and sends a quarter of a region's pixels", "[engine][cycles]") {
  // host.allocation=split cuts a bottleneck region into quadrants: each is its own job, whose
  // reconstruction and pixel transfer cover 64 x 64 pixels, at every fidelity.
  FrameJob f = frame({1}, 20, TileSource::cache);
  f.nodes[0].regions[0].quadrant = 2;
  const double expected = bin_arrival(20, 1) + 20 * kTile + region_tail_s(64 * 64);
  for (const char* fidelity : {"lt", "analytic"}) {
    INFO(fidelity);
    const auto stats = simulate(engine_config(1, fidelity), {f});
    REQUIRE(stats.size() == 1);
    CHECK(stats[0].nodes[0].reconstruction_busy_s == Approx(cycles_s(64 * 64)).epsilon(1e-9));
    CHECK(stats[0].frame_time_s == Approx(expected).margin(5e-12));  // each term rounded to the picosecond
  }
}

TEST_CASE("engine: a tile from the host arrives after AGP, the ring's hops and the tile-cache write",
          "[engine][links]") {
  // Node 2 of 3 (ring stop 3) gets one tile from the host, after its region job's bin: AGP latency,
  // the bin's 24 bytes and the tile's 2 KB at 533 MB/s, three hops of 10 ns and 2 KB at 1 GB/s on
  // the ring (each hop serializes the whole tile: store and forward), then 2 KB into the tile
  // cache at 133 MB/s.
  const auto stats = simulate(engine_config(3, "lt"), {frame({0, 0, 1}, 1, TileSource::host)});
  const double arrival = 1e-6 + (bin_bytes(1) + 2048) / 533e6 + 3 * (10e-9 + 2048 / 1e9) + 2048 / 133e6;
  CHECK(stats[0].nodes[2].stall_host_s == Approx(arrival).epsilon(1e-6));
  CHECK(stats[0].nodes[2].stall_peer_s == 0);
  CHECK(stats[0].host_tiles == 1);
  CHECK(stats[0].agp_bytes == 2048 + bin_bytes(1));
}

TEST_CASE("engine: lt and at agree exactly when nothing is contended", "[engine][fidelity]") {
  // One node whose regions are far apart in time and a 64 Gb/s ring, so no two transfers ever
  // share a link or port, and no work for the sample processors at the swap (which lt does not
  // model). Two engines in one kernel must not interfere: both run side by side.
  const std::vector<FrameJob> frames = {frame({3}, 6, TileSource::cache, 0), frame({2}, 9, TileSource::cache, 1)};
  Config lt = engine_config(1, "lt"), at = engine_config(1, "at");
  for (Config* c : {&lt, &at}) {
    c->set("ring.bandwidth=64 Gb/s");
    c->set("reconstruction.steal_cycles_per_pixel=0");
  }
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lb(frames);
  WarpEngine a("lt_engine", EngineParams::from(lt), la), b("at_engine", EngineParams::from(at), lb);
  sc_core::sc_start();
  REQUIRE(a.stats().size() == 2);
  REQUIRE(b.stats().size() == 2);
  Config an = lt;
  an.set("sim.fidelity=analytic");
  const auto c = simulate(an, frames);
  for (std::size_t f = 0; f < 2; ++f) {
    CHECK(a.stats()[f].frame_time_s == b.stats()[f].frame_time_s);
    CHECK(a.stats()[f].frame_time_s == c[f].frame_time_s);
    CHECK(a.stats()[f].nodes[0].finish_s == b.stats()[f].nodes[0].finish_s);
    CHECK(a.stats()[f].nodes[0].finish_s == c[f].nodes[0].finish_s);
    CHECK(a.stats()[f].nodes[0].warp_s == c[f].nodes[0].warp_s);
    CHECK(a.stats()[f].bottleneck == c[f].bottleneck);
  }
}

TEST_CASE("engine: lt and analytic count the same work and respect capacity where a link binds", "[engine][fidelity]") {
  FrameJob mixed = frame({2, 1, 2}, 5, TileSource::host, 0);
  for (auto& d : mixed.nodes[2].deliveries) d = TileDelivery{d.tile, TileSource::peer, we::contract::NodeId(0)};
  const std::vector<FrameJob> frames = {mixed, frame({1, 2, 1}, 3, TileSource::cache, 1)};
  Config lt = engine_config(3, "lt"), an = engine_config(3, "analytic"), at = engine_config(3, "at");
  for (Config* cfg : {&lt, &an, &at})
    cfg->set("frame_buffer.pixel_bytes=8 B");  // so the link into the frame buffer binds
  lt.set("sim.quantum=1 us");  // a window shorter than a region's pixels on the link: lt sees them queue
  const auto c = simulate(an, frames);
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lat(frames);
  WarpEngine a("lt_engine", EngineParams::from(lt), la);
  WarpEngine t("at_engine", EngineParams::from(at), lat);
  sc_core::sc_start();
  REQUIRE(c.size() == 2);
  for (std::size_t f = 0; f < 2; ++f) {
    INFO("frame " << f);
    const FrameStats &l = a.stats()[f], &x = t.stats()[f];
    // Five regions' pixels cross the one link into the frame buffer: 5 x 128 KB at 1 GB/s is longer
    // than the frame with every link idle. analytic's roofline takes the link's busy time; lt
    // charges the link by bandwidth, so its pixels arrive later than with an idle link, and no
    // frame is shorter than the link's work, at any fidelity.
    CHECK(c[f].ring_busiest_link_s == Approx(l.ring_busiest_link_s));
    CHECK(c[f].frame_time_s == Approx(l.ring_busiest_link_s).epsilon(1e-12));
    CHECK(c[f].bottleneck == "ring");
    CHECK(l.frame_time_s >= l.ring_busiest_link_s * (1 - 1e-12));
    CHECK(x.frame_time_s >= x.ring_busiest_link_s * (1 - 1e-12));
    // lt is its own approximation: it waits for the link where analytic only bounds the frame, so
    // it comes closer to at; where every region's pixels are offered in one quantum (frame 1) none
    // waits for another, and lt meets analytic's roofline (measured: at 0.944 / 0.619 ms, lt 0.729
    // / 0.524, analytic 0.655 / 0.524).
    CHECK(l.frame_time_s >= c[f].frame_time_s);
    CHECK(std::abs(l.frame_time_s - x.frame_time_s) <= std::abs(c[f].frame_time_s - x.frame_time_s));
    if (f == 0) CHECK(l.frame_time_s > c[f].frame_time_s * 1.05);
    CHECK(l.host_tiles == c[f].host_tiles);
    CHECK(l.peer_tiles == c[f].peer_tiles);
    CHECK(l.agp_bytes == c[f].agp_bytes);
    CHECK(l.ring_bytes == c[f].ring_bytes);
    for (std::size_t n = 0; n < 3; ++n) {
      CHECK(l.nodes[n].tile_cache_busy_s == Approx(c[f].nodes[n].tile_cache_busy_s));
      CHECK(l.nodes[n].reconstruction_busy_s == Approx(c[f].nodes[n].reconstruction_busy_s));
    }
  }
}

TEST_CASE("engine: at is slower than lt when the AGP link is contended", "[engine][fidelity]") {
  const std::vector<FrameJob> frames = {frame({2, 2, 2, 2}, 40, TileSource::host)};
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lb(frames);
  WarpEngine a("lt_engine", EngineParams::from(engine_config(4, "lt")), la),
      b("at_engine", EngineParams::from(engine_config(4, "at")), lb);
  sc_core::sc_start();
  CHECK(b.stats()[0].frame_time_s > a.stats()[0].frame_time_s);
}

TEST_CASE("engine: a cell transition that overflows AGP stretches the frame and the summary names the host tiles",
          "[engine][links]") {
  // 8 nodes x 300 new tiles: 2400 x 2 KB at 533 MB/s is 9.2 ms on AGP, against 300 x 13.5 us =
  // 4 ms of warping and 300 x 15.4 us = 4.6 ms of tile-cache writes a node: the host link sets the
  // pace. The frame before renders the same regions from tiles already cached.
  const std::vector<int> one_each(8, 1);
  const auto stats = simulate(engine_config(8, "at"),
                              {frame(one_each, 300, TileSource::cache, 0), frame(one_each, 300, TileSource::host, 1)});
  REQUIRE(stats.size() == 2);
  CHECK(stats[0].bottleneck == "node_7.warp_array");  // its bin is the last of eight on AGP
  // The eight bins over AGP, warping, then eight regions' 64 KB of pixels queueing on the ring to
  // the frame buffer.
  CHECK(stats[0].frame_time_s ==
        Approx(8 * bin_bytes(300) / 533e6 + 300 * cycles_s(4048) + cycles_s(128 * 128) + 8 * 128 * 128 * 4 / 1e9)
            .epsilon(0.01));
  CHECK(stats[1].bottleneck == "host_tiles");  // the critical node waited for the host's tiles most
  CHECK(stats[1].frame_time_s >= 2400 * 2048 / 533e6);
  CHECK(stats[1].frame_time_s > 1.9 * stats[0].frame_time_s);  // stretched: the same work took about twice as long
  CHECK(stats[1].agp_busy_s == Approx((2400 * 2048 + 8 * bin_bytes(300)) / 533e6).epsilon(1e-6));
  // The run's summary: the worst frame is the transition, and its bottleneck the host's tiles.
  std::vector<we::cli::FrameRecord> records(2);
  for (std::size_t f = 0; f < 2; ++f) records[f].engine = stats[f];
  const auto summary = we::cli::summarize(records);
  CHECK(summary.worst_frame == 1);
  CHECK(summary.worst_bottleneck == "host_tiles");
  CHECK_THAT(we::cli::summary_table(summary, engine_config(8, "at")),
             Catch::Contains("worst frame's bottleneck") && Catch::Contains("  host_tiles\n"));
}

TEST_CASE("engine: more nodes than regions leave the spares idle", "[engine][nodes]") {
  const auto stats = simulate(engine_config(8, "lt"), {frame({1, 1, 1, 0, 0, 0, 0, 0}, 2, TileSource::cache)});
  CHECK(stats[0].nodes[0].tiles == 2);
  CHECK(stats[0].nodes[7].tiles == 0);
  CHECK(stats[0].nodes[7].warp_s == 0);
  CHECK(stats[0].frame_time_s > 0);
}

TEST_CASE("engine: 1 node and 128 nodes both run", "[engine][nodes]") {
  std::vector<int> one_each(128, 1);
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  std::vector<FrameJob> small = {frame({5}, 3, TileSource::host)};
  std::vector<FrameJob> big = {frame(one_each, 2, TileSource::host)};
  we::contract::FrameList ls(small), lb(big);
  WarpEngine a("one", EngineParams::from(engine_config(1, "at")), ls),
      b("many", EngineParams::from(engine_config(128, "at")), lb);
  sc_core::sc_start();
  CHECK(a.stats()[0].nodes[0].tiles == 15);
  CHECK(b.stats()[0].nodes[127].tiles == 2);
  CHECK(b.stats()[0].host_tiles == 256);
}

TEST_CASE("engine: peers forward tiles they hold, over the ring, not AGP", "[engine][links]") {
  FrameJob f = frame({0, 1}, 4, TileSource::peer);
  for (auto& d : f.nodes[1].deliveries) d.from = we::contract::NodeId(0);
  const auto stats = simulate(engine_config(2, "lt"), {f});
  CHECK(stats[0].peer_tiles == 4);
  CHECK(stats[0].host_tiles == 0);
  // Four forward requests and node 1's bin (its header, an entry for each of its four tiles) cross AGP.
  CHECK(stats[0].agp_bytes == 4 * 16 + (16 + 4 * 8));
  CHECK(stats[0].nodes[1].tiles == 4);
}

TEST_CASE("engine: the VCD trace at tiles level has every node's state and tile, the links and the frame number",
          "[engine][trace]") {
  we::test::TempDir dir;
  const std::string base = (dir.path / "trace").string();
  Config cfg = engine_config(2, "lt");
  cfg.set("sim.trace_level=tiles");
  const auto stats =
      simulate(cfg, {frame({1, 1}, 3, TileSource::host, 0), frame({1, 1}, 3, TileSource::cache, 1)}, base);
  REQUIRE(stats.size() == 2);
  const std::string vcd = we::test::slurp(base + ".vcd");
  // Scopes follow the module hierarchy: warpengine.node_0.state is `state` in scope node_0.
  for (const char* s :
       {"$scope module warpengine $end", "$scope module node_1 $end", "state [31:0]", "region [31:0]", "tile [31:0]",
        "$scope module agp $end", "$scope module host_to_node_0 $end", "$scope module node_1_to_frame_buffer $end",
        "$scope module frame_buffer_to_host $end", "frame [31:0]", "$scope module tile_cache $end", "busy"}) {
    INFO(s);
    CHECK_THAT(vcd, Catch::Contains(s));
  }
  CHECK_THAT(vcd, Catch::Contains("$enddefinitions"));
  // The GTKWave save file beside it opens it by its name, every signal it lists is in the VCD (as
  // scope and name), and each node's state is shown through the filter, which names every state.
  const std::string gtkw = we::test::slurp(base + ".gtkw");
  CHECK_THAT(gtkw, Catch::Contains("[dumpfile] \"trace.vcd\"") &&
                       Catch::Contains("^1 trace_states.txt\n+{state} SystemC.warpengine.node_1.state[31:0]\n"));
  CHECK_THAT(gtkw,
             Catch::Contains("+{ring/node_1_to_frame_buffer} SystemC.warpengine.ring.node_1_to_frame_buffer.busy\n"));
  CHECK_THAT(gtkw, Catch::Contains("-node_0\n") && Catch::Contains("-links\n") && Catch::Contains("-host\n"));
  std::istringstream lines(gtkw);
  int listed = 0;
  for (std::string line; std::getline(lines, line);) {
    // "+{alias} SystemC.warpengine.PART.NAME[31:0]": the VCD's scope PART and NAME.
    if (line.rfind("+{", 0) != 0) continue;
    line = line.substr(line.find("} SystemC.") + 10);
    line = line.substr(0, line.find('['));
    ++listed;
    const auto dot = line.rfind('.');
    const std::string scope = line.substr(line.rfind('.', dot - 1) + 1, dot - line.rfind('.', dot - 1) - 1);
    INFO(line);
    CHECK_THAT(
        vcd, Catch::Contains("$scope module " + scope + " $end") && Catch::Contains(" " + line.substr(dot + 1) + " "));
  }
  CHECK(listed == 1 + 2 * 3 + 1 + 4 + 2);  // the frame; state, region, tile a node; AGP, 4 ring links, 2 tile caches
  const std::string states = we::test::slurp(base + "_states.txt");
  for (const char* s : {"0 idle\n", "1 wait_tile\n", "2 warping\n", "3 output\n", "4 stall_cache\n", "5 stall_buffer\n",
                        "6 stall_bank\n", "7 stall_ring\n"})
    CHECK_THAT(states, Catch::Contains(s));
}

TEST_CASE("engine: the regions-level trace keeps states, regions and links, drops tiles, and is smaller",
          "[engine][trace]") {
  we::test::TempDir dir;
  const std::vector<FrameJob> frames = {frame({2, 2, 2}, 20, TileSource::host, 0),
                                        frame({2, 2, 2}, 20, TileSource::cache, 1)};
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  std::vector<std::unique_ptr<WarpEngine>> engines;
  std::vector<std::unique_ptr<we::contract::FrameList>> lists;
  std::vector<sc_core::sc_trace_file*> files;
  std::vector<std::unique_ptr<we::model::TraceLayout>> layouts;
  for (const char* level : {"off", "regions", "tiles"}) {
    lists.push_back(std::make_unique<we::contract::FrameList>(frames));
    engines.push_back(std::make_unique<WarpEngine>(level, EngineParams::from(engine_config(3, "lt")), *lists.back()));
    if (std::string(level) == "off") continue;
    files.push_back(sc_core::sc_create_vcd_trace_file((dir.path / level).string().c_str()));
    layouts.push_back(std::make_unique<we::model::TraceLayout>(files.back()));
    engines.back()->trace(*layouts.back(), std::string(level) == "tiles");
  }
  sc_core::sc_start();
  for (auto* f : files) sc_core::sc_close_vcd_trace_file(f);
  // Tracing changes no figure: untraced, region-traced and tile-traced runs agree exactly.
  for (std::size_t f = 0; f < 2; ++f)
    for (std::size_t e = 1; e < 3; ++e) {
      CHECK(engines[e]->stats()[f].frame_time_s == engines[0]->stats()[f].frame_time_s);
      for (std::size_t n = 0; n < 3; ++n)
        CHECK(engines[e]->stats()[f].nodes[n].finish_s == engines[0]->stats()[f].nodes[n].finish_s);
    }
  const std::string regions = we::test::slurp((dir.path / "regions.vcd").string());
  const std::string tiles = we::test::slurp((dir.path / "tiles.vcd").string());
  CHECK_THAT(regions, Catch::Contains("state [31:0]"));
  CHECK_THAT(regions, Catch::Contains("region [31:0]"));
  CHECK_THAT(regions, Catch::Contains("frame [31:0]"));
  CHECK_THAT(regions, !Catch::Contains("tile [31:0]"));
  CHECK_THAT(regions, Catch::Contains("$scope module node_2_to_frame_buffer $end") && Catch::Contains("busy"));
  INFO("regions " << regions.size() << " B, tiles " << tiles.size() << " B");
  CHECK(regions.size() * 3 < tiles.size() * 2);  // measured: 11.1 against 22.8 KB
}

namespace {

// Head-of-line blocking on the ring: node 1 (stop 2) renders 2M costly host tiles while it
// forwards M tiles each to nodes 2 and 4 and the host sends M tiles through it to node 3, so its
// outgoing link carries 1.5 times what the links into it do while that lasts. A deep stop 2 keeps
// the through traffic in its buffer and node 1's own tiles flow; a stop of depth 2 holds the link
// into it, and node 1's tiles queue behind the blocked ones.
std::vector<FrameJob> head_of_line_frame(int m) {
  FrameJob f;
  f.nodes.resize(5);
  std::uint16_t next = 0;
  auto region = [&](int node, int tiles, std::uint32_t subsamples, TileSource source) {
    we::contract::RegionJob rj{RegionId(f.regions++), {}};
    for (int t = 0; t < tiles; ++t) {
      const TileId id{static_cast<std::uint32_t>(node), next++, 0, 0};
      rj.tiles.push_back(TileJob{id, 0, 256, subsamples});
      f.nodes[static_cast<std::size_t>(node)].deliveries.push_back(TileDelivery{id, source, we::contract::NodeId(1)});
    }
    f.nodes[static_cast<std::size_t>(node)].regions.push_back(rj);
  };
  region(1, 2 * m, 16 * 256, TileSource::host);
  region(3, m, 256, TileSource::host);
  region(2, m, 256, TileSource::peer);
  region(4, m, 256, TileSource::peer);
  return {f};
}

Config saturated_ring(int depth) {
  Config c = engine_config(5, "at");
  c.set("ring.bandwidth=2 Gb/s");
  c.set("tile_cache.bandwidth=100 GB/s");
  c.set("ring.buffer_depth=" + std::to_string(depth));
  return c;
}

}  // namespace

TEST_CASE("engine: ring stops of depth 2 under saturation finish the frame, later than deep ones", "[engine][ring]") {
  const auto frames = head_of_line_frame(60);
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lb(frames);
  WarpEngine shallow("shallow", EngineParams::from(saturated_ring(2)), la),
      deep("deep", EngineParams::from(saturated_ring(1000)), lb);
  sc_core::sc_start();
  REQUIRE(shallow.finished());  // no deadlock: every region reached the frame buffer
  REQUIRE(deep.finished());
  REQUIRE(shallow.stats().size() == 1);
  const double s = shallow.stats()[0].frame_time_s, d = deep.stats()[0].frame_time_s;
  // Node 1 warps 120 tiles of 20.3 us, so about 2.44 ms is its floor.
  CHECK(shallow.frame_buffer().swaps() == 1);
  // Measured: 4.311 ms at depth 2 against 3.563 ms deep: a full stop holds the link feeding it,
  // and what waits behind its head waits too (head-of-line blocking).
  CHECK(s > d);
  // The shallow stops filled and never held more than their depth; the deep ones held more.
  std::uint64_t shallow_most = 0, deep_most = 0;
  for (int i = 0; i < shallow.ring().stops(); ++i) {
    shallow_most = std::max(shallow_most, shallow.ring().stop(i).transit_slots().high_water());
    deep_most = std::max(deep_most, deep.ring().stop(i).transit_slots().high_water());
  }
  CHECK(shallow_most == 2);
  CHECK(deep_most > 2);
  // Same work either way: the same bytes crossed the ring.
  CHECK(shallow.stats()[0].ring_bytes == deep.stats()[0].ring_bytes);
}

TEST_CASE("engine: a node's forwards wait for a slot in its stop's injection buffer", "[engine][ring]") {
  // Node 0 forwards 60 tiles to node 1 while the host sends it 20 of its own: forward requests of
  // 16 bytes reach it faster than its ring link takes a tile (8.7 us), and its port reads one in
  // 0.02 us. With stops of depth 2 a forward waits at the port for a slot; with deep stops the
  // forwarded tiles pile up at the stop.
  auto make = [] {
    FrameJob f = frame({1, 1}, 60, TileSource::peer, 0);
    f.nodes[0] = frame({1}, 20, TileSource::host, 0).nodes[0];
    for (auto& t : f.nodes[0].regions[0].tiles) t.tile.image = 7;  // not node 1's tiles
    for (auto& d : f.nodes[0].deliveries) d.tile.image = 7;
    for (auto& d : f.nodes[1].deliveries) d.from = we::contract::NodeId(0);
    return std::vector<FrameJob>{f};
  };
  const auto frames = make();
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lb(frames);
  auto two_nodes = [](Config c) {
    c.set("nodes=2");
    return EngineParams::from(c);
  };
  WarpEngine shallow("shallow_forwards", two_nodes(saturated_ring(2)), la),
      deep("deep_forwards", two_nodes(saturated_ring(1000)), lb);
  sc_core::sc_start();
  REQUIRE(shallow.finished());
  REQUIRE(deep.finished());
  CHECK(shallow.ring().stop(1).injection_slots().high_water() == 2);
  CHECK(deep.ring().stop(1).injection_slots().high_water() > 10);  // measured: 40
  CHECK(shallow.stats()[0].ring_bytes == deep.stats()[0].ring_bytes);
}

TEST_CASE("engine: analytic's frame is never shorter than a resource's busy time, and names that resource",
          "[engine][fidelity]") {
  // A cold frame where node 0 forwards every other node's tiles: its tile-cache port reads 3 x 60
  // tiles (2 KB at 133 MB/s: 15.4 us each, 2.8 ms) while each node warps 60 tiles (0.81 ms).
  FrameJob cold = frame({1, 1, 1, 1}, 60, TileSource::host, 0);
  for (auto& d : cold.nodes[0].deliveries) d.source = TileSource::cache;
  for (std::size_t n = 1; n < 4; ++n)
    for (auto& d : cold.nodes[n].deliveries) d = TileDelivery{d.tile, TileSource::peer, we::contract::NodeId(0)};
  const auto st = simulate(engine_config(4, "analytic"), {cold});
  REQUIRE(st.size() == 1);
  for (const auto& nd : st[0].nodes) {
    CHECK(st[0].frame_time_s >= nd.tile_cache_busy_s);
    CHECK(st[0].frame_time_s >= nd.warp_s);
    CHECK(st[0].frame_time_s >= nd.reconstruction_busy_s);
  }
  CHECK(st[0].frame_time_s >= st[0].agp_busy_s);
  CHECK(st[0].frame_time_s >= st[0].ring_busiest_link_s);
  CHECK(st[0].nodes[0].tile_cache_busy_s == Approx(3 * 60 * 2048 / 133e6).epsilon(1e-6));
  CHECK(st[0].bottleneck == "node_0.tile_cache");
}

TEST_CASE("engine: at reserves every hop in time order, so a cold all-peer frame lasts about its busiest port's work",
          "[engine][fidelity]") {
  // Each of 4 nodes renders 400 tiles that its neighbour forwards: every tile-cache port reads 400
  // tiles for a neighbour and writes 400 of its own (2 KB at 133 MB/s, 15.4 us each: 12.3 ms), all
  // requested within the first 0.7 ms of AGP. A port that works whenever it has work ends the
  // frame near its 12.3 ms; booked in issue order, each hop's reservation made when the host
  // issued the tile, the ports sat idle behind reservations made for later.
  FrameJob cold = frame({1, 1, 1, 1}, 400, TileSource::peer, 0);
  for (std::size_t n = 0; n < 4; ++n)
    for (auto& d : cold.nodes[n].deliveries) d.from = we::contract::NodeId(static_cast<int>((n + 1) % 4));
  const auto st = simulate(engine_config(4, "at"), {cold});
  REQUIRE(st.size() == 1);
  double busiest = 0;
  for (const auto& nd : st[0].nodes) busiest = std::max(busiest, nd.tile_cache_busy_s);
  CHECK(busiest == Approx(800 * 2048 / 133e6).epsilon(1e-6));
  // At least the work, and within the last tile's warp and write, a region's filter and the four
  // regions' pixels on the link into the frame buffer of it (measured: 12.65 ms against the
  // ports' 12.32 ms; 28.3 ms when every hop was reserved as the host issued it).
  const double tail = cycles_s(4048) + 4 * 2048 / 133e6 + cycles_s(128 * 128) + 4 * 128 * 128 * 4 / 1e9;
  CHECK(st[0].frame_time_s >= busiest);
  CHECK(st[0].frame_time_s <= busiest + tail);
}

namespace {
// A VCD's value changes: for each signal (scope path and name, as "node_0.tile_cache.busy"), its
// value from each time on, in ps.
std::map<std::string, std::map<long long, long long>> vcd_changes(const std::string& vcd) {
  std::map<std::string, std::string> name_of;  // VCD id -> name
  std::map<std::string, std::map<long long, long long>> out;
  std::vector<std::string> scopes;
  std::istringstream in(vcd);
  long long now = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream w(line);
    std::string first;
    w >> first;
    if (first == "$scope") {
      std::string kind, name;
      w >> kind >> name;
      scopes.push_back(name);
    } else if (first == "$upscope") {
      scopes.pop_back();
    } else if (first == "$var") {
      std::string type, bits, id, name;
      w >> type >> bits >> id >> name;
      std::string path;
      for (std::size_t i = 1; i < scopes.size(); ++i) path += scopes[i] + ".";  // below the top (SystemC)
      name_of[id] = path + name;
    } else if (!first.empty() && first[0] == '#') {
      now = std::stoll(first.substr(1));
    } else if (!first.empty() && first[0] == 'b') {
      std::string id;
      w >> id;
      if (name_of.count(id)) out[name_of[id]][now] = std::stoll(first.substr(1), nullptr, 2);
    } else if (!first.empty() && (first[0] == '0' || first[0] == '1') && name_of.count(first.substr(1))) {
      out[name_of[first.substr(1)]][now] = first[0] - '0';
    }
  }
  return out;
}
}  // namespace

TEST_CASE("engine: at's trace shows no tile-cache port idle while a request waits for it",
          "[engine][trace][fidelity]") {
  // The cold all-peer frame: every port has writes and forward reads queued for most of the frame.
  FrameJob cold = frame({1, 1, 1, 1}, 60, TileSource::peer, 0);
  for (std::size_t n = 0; n < 4; ++n)
    for (auto& d : cold.nodes[n].deliveries) d.from = we::contract::NodeId(static_cast<int>((n + 1) % 4));
  we::test::TempDir dir;
  const std::string base = (dir.path / "trace").string();
  Config cfg = engine_config(4, "at");
  cfg.set("sim.trace_level=tiles");
  simulate(cfg, {cold}, base);
  const auto changes = vcd_changes(we::test::slurp(base + ".vcd"));
  int ports = 0;
  for (int n = 0; n < 4; ++n) {
    const std::string port = "warpengine.node_" + std::to_string(n) + ".tile_cache.";
    INFO(port);
    REQUIRE(changes.count(port + "busy"));
    REQUIRE(changes.count(port + "waiting"));
    // Walk both signals' changes in time: a stretch where the port is idle and something waits is a fault.
    long long busy = 0, waiting = 0, most = 0;
    std::set<long long> times;
    for (const auto& [t, v] : changes.at(port + "busy")) times.insert(t);
    for (const auto& [t, v] : changes.at(port + "waiting")) times.insert(t);
    long long idle_waiting_ps = 0, last = 0;
    bool faulty = false;
    for (long long t : times) {
      if (faulty) idle_waiting_ps += t - last;
      if (auto b = changes.at(port + "busy").find(t); b != changes.at(port + "busy").end()) busy = b->second;
      if (auto q = changes.at(port + "waiting").find(t); q != changes.at(port + "waiting").end()) waiting = q->second;
      most = std::max(most, waiting);
      faulty = busy == 0 && waiting > 0;
      last = t;
    }
    CHECK(idle_waiting_ps == 0);
    CHECK(most > 1);  // requests did queue: the check had something to find
    ++ports;
  }
  CHECK(ports == 4);
}
