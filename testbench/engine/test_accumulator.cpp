// The region accumulator's sample processors against closed forms: an even spread costs nothing,
// one busy processor serializes the tile's subsamples; the host frame's real spread is what the
// warpbuffer receives.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <memory>
#include <numeric>

#include "common/engine_jobs.hpp"
#include "host/host_model.hpp"
#include "model/engine/warp_engine.hpp"
#include "scenes/scene.hpp"
#include "testbench/cli/run_stats.hpp"
#include "testbench/harness/subsample_spreads.hpp"

using namespace we::model;
using namespace we::test;  // common/engine_jobs.hpp: configs, frames and what they cost
using namespace we::harness;
using we::config::Config;
using we::contract::FrameJob;
using we::contract::TileSource;

namespace {

// Every tile's subsamples split over the processors by fixed weights.
struct FixedSpread final : SubsampleSpread {
  std::vector<double> weights;
  void spread(const we::contract::RegionJob& region, const WarpbufferBanks& banks,
              std::vector<BankLoad>& out) override {
    REQUIRE(static_cast<int>(weights.size()) == banks.processors());
    const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
    out.clear();
    for (const auto& t : region.tiles) {
      BankLoad l;
      for (double w : weights) l.push_back(static_cast<std::uint64_t>(double(t.subsamples) * w / sum));
      out.push_back(l);
    }
  }
};

}  // namespace

TEST_CASE("region accumulator: locations interleave over the sample processors in blocks", "[engine][accumulator]") {
  const WarpbufferBanks four(4);
  CHECK(four.processors() == 4);
  // A pixel's 2x2 locations (2x2 supersampling) fall on four different processors.
  CHECK(four.of(0, 0) == 0);
  CHECK(four.of(1, 0) == 1);
  CHECK(four.of(0, 1) == 2);
  CHECK(four.of(1, 1) == 3);
  CHECK(four.of(2, 2) == 0);
  CHECK(four.of(-1, -1) == 3);  // the guard band left of and above the screen
  const WarpbufferBanks eight(8), seven(7), one(1);
  CHECK(eight.of(3, 1) == 7);
  CHECK(eight.of(4, 0) == 0);
  CHECK(seven.of(6, 5) == 6);
  CHECK(one.of(5, 9) == 0);
}

TEST_CASE("region accumulator: an even spread costs no stall, and analytic, lt and at agree exactly",
          "[engine][accumulator][fidelity]") {
  const std::vector<FrameJob> frames = {frame({1}, 20, TileSource::cache)};
  FixedSpread even;
  even.weights = {1, 1, 1, 1};
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  we::contract::FrameList la(frames), lb(frames);
  WarpEngine lt("lt_engine", EngineParams::from(engine_config(1, "lt")), la),
      at("at_engine", EngineParams::from(engine_config(1, "at")), lb, &even);
  sc_core::sc_start();
  const auto an = simulate(engine_config(1, "analytic"), frames);
  REQUIRE(at.stats().size() == 1);
  const auto& a = at.stats()[0];
  CHECK(a.nodes[0].stall_bank_s == 0);
  CHECK(a.frame_time_s == lt.stats()[0].frame_time_s);
  CHECK(a.frame_time_s == an[0].frame_time_s);
  CHECK(a.frame_time_s == Approx(bin_arrival(20, 1) + 20 * kTile + region_tail_s(128 * 128)).margin(5e-12));
  // Each processor resolved a quarter of the subsamples at 4 cycles each: the warp array's output time.
  const auto& acc = at.node(0).region_accumulator();
  for (int p = 0; p < 4; ++p) CHECK(acc.processor(p).subsamples() == 20 * 512);
  CHECK(a.nodes[0].sample_processor_busy_s == Approx(cycles_s(20 * 2048)).epsilon(1e-12));
  CHECK(a.bottleneck == "node_0.warp_array");
}

TEST_CASE(
    "region accumulator: subsamples all on one processor cost subsamples x subsample_cycles, less the "
    "queue's overlap with the next warp",
    "[engine][accumulator]") {
  FixedSpread one;
  one.weights = {1, 0, 0, 0};
  const std::vector<FrameJob> jobs = {frame({1}, 20, TileSource::cache)};
  we::contract::FrameList frames(jobs);
  const auto st = simulate(engine_config(1, "at"), frames, {}, &one);
  REQUIRE(st.size() == 1);
  // A tile: 2000 warp cycles, then 2048 subsamples through one processor at 4 cycles each (8192).
  // Its queue of 64 lets the warp array go on 256 cycles before the processor is done, so the
  // next tile's warp ends 2000 - 256 = 1744 cycles after the processor finished: each tile after
  // the first adds 1744 + 8192 = 9936 cycles, and the region swaps when the processor is done.
  const double done = cycles_s(2000 + 8192 + 19 * 9936);
  CHECK(st[0].frame_time_s == Approx(bin_arrival(20, 1) + done + region_tail_s(128 * 128)).epsilon(1e-7));
  // Each tile waits 8192 - 256 - 2048 cycles for the queue, and the region's end 256 for the backlog.
  CHECK(st[0].nodes[0].stall_bank_s == Approx(cycles_s(20 * 5888 + 256)).epsilon(1e-7));
  CHECK(st[0].nodes[0].warp_s == Approx(20 * kTile).epsilon(1e-12));  // the cycle model's part
  CHECK(st[0].bottleneck == "node_0.region_accumulator");
  // stats.csv's bank_stall_ms is that stall, in ms.
  std::vector<we::cli::FrameRecord> records(1);
  records[0].engine = st[0];
  CHECK(we::cli::longest_bank_stall_s(st[0]) == st[0].nodes[0].stall_bank_s);
  CHECK_THAT(we::cli::stats_csv(records),
             Catch::Contains(fmt::format(",{:.6f},0,", st[0].nodes[0].stall_bank_s * 1e3)));  // then critical_node 0
}

TEST_CASE("region accumulator: at lt the sample processors are not modelled", "[engine][accumulator]") {
  FixedSpread one;
  one.weights = {1, 0, 0, 0};
  const std::vector<FrameJob> jobs = {frame({1}, 5, TileSource::cache)};
  we::contract::FrameList frames(jobs);
  const auto st = simulate(engine_config(1, "lt"), frames, {}, &one);
  CHECK(st[0].nodes[0].stall_bank_s == 0);
  CHECK(st[0].frame_time_s == Approx(bin_arrival(5, 1) + 5 * kTile + region_tail_s(128 * 128)).margin(5e-12));
}

namespace {

// The small town's first frame. Split allocation on 4 nodes cuts some of the 2x2 regions into
// quadrant jobs, each its own half-size warpbuffer.
struct TownFrame {
  explicit TownFrame(const std::string& allocation) {
    cfg.set("scene.name=town");
    cfg.set("scene.scale=0.1");
    cfg.set("output.resolution=200x136");
    cfg.set(allocation == "split" ? "nodes=4" : "nodes=2");
    cfg.set("host.allocation=" + allocation);
    scene =
        std::make_unique<we::scenes::Scene>(we::scenes::Scene::open(cfg.text("scene.name"), cfg.real("scene.scale")));
  }
  // Plans the frame, counted by `render`'s first pass when given, else by the host's counting
  // warps, which count the loads on `banks`.
  void plan(we::host::BinRenderer* render, const WarpbufferBanks* banks = nullptr) {
    we::host::HostModel host(cfg, *scene);
    frame = std::make_unique<we::host::HostFrame>(
        host.plan(we::host::output_path(cfg, *scene).front(), 0,
                  render ? we::host::PlanDetail::rendered(*render) : we::host::PlanDetail::counted(banks)));
  }
  Config cfg;
  std::unique_ptr<we::scenes::Scene> scene;
  std::unique_ptr<we::host::HostFrame> frame;
};

}  // namespace

TEST_CASE("region accumulator: the host frame's spread counts what each region's warpbuffer receives",
          "[engine][accumulator][host]") {
  const std::string allocation = GENERATE(std::string("static"), std::string("split"));
  INFO(allocation);
  TownFrame town(allocation);
  const Config& cfg = town.cfg;
  HostFrameSpread spread(cfg);
  town.plan(nullptr, &spread.banks());
  const we::host::HostFrame& frame = *town.frame;
  spread.set_frame(frame);
  const WarpbufferBanks banks(4);
  const auto kp = we::host::kernel_params(cfg);
  const auto layout = we::ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp);
  const auto quarters = we::ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp, 64, 64);
  int quadrant_jobs = 0;
  we::ibrw::TileRasterizer raster(kp);
  we::ibrw::Warpbuffer wb;
  std::uint64_t total = 0;
  BankLoad sums(4, 0);
  for (const auto& nj : frame.job.nodes)
    for (const auto& region : nj.regions) {
      std::vector<BankLoad> loads;
      spread.spread(region, banks, loads);
      REQUIRE(loads.size() == region.tiles.size());
      const int rx = region.region.value % layout.columns(), ry = region.region.value / layout.columns(),
                q = region.quadrant;
      quadrant_jobs += q >= 0;
      for (std::size_t k = 0; k < region.tiles.size(); ++k) {
        // The same tile into the region's real warpbuffer: it counts every subsample that lands.
        const auto& p = frame.primitives[region.tiles[k].primitive];
        const auto& img = *frame.images.at(p.image);
        if (q < 0)
          layout.prepare(wb, rx, ry);
        else
          quarters.prepare(wb, 2 * rx + q % 2, 2 * ry + q / 2);
        raster.warp(img, p.tile, we::ibrw::WarpTransform::between(img.camera, frame.camera, kp.supersampling), p.mask);
        raster.rasterize(wb);
        const std::uint64_t got = std::accumulate(loads[k].begin(), loads[k].end(), std::uint64_t{0});
        CHECK(got == static_cast<std::uint64_t>(wb.arrivals()));
        CHECK(got <= region.tiles[k].subsamples);  // a region sees at most the tile's subsamples
        total += got;
        for (int b = 0; b < 4; ++b) sums[std::size_t(b)] += loads[k][std::size_t(b)];
      }
    }
  REQUIRE(total > 10000);
  if (allocation == "split") CHECK(quadrant_jobs > 0);
  // The town's subsamples spread nearly evenly, as the paper expects (2.2): every processor within 10 %.
  for (int b = 0; b < 4; ++b) CHECK(double(sums[std::size_t(b)]) == Approx(double(total) / 4).epsilon(0.1));
}

TEST_CASE("region accumulator: the spread counted while rendering is the host frame's, on one and on two workers",
          "[engine][accumulator][host]") {
  const std::string allocation = GENERATE(std::string("static"), std::string("split"));
  const int workers = GENERATE(1, 2);
  INFO(allocation << ", " << workers << " workers");
  // The renderer's first pass renders every region whole (and counts the frame), its second the
  // quadrants split allocation cut: both passes' loads are checked.
  TownFrame town(allocation), counted(allocation);
  RenderedLoads loads(town.cfg);
  we::host::FrameRenderer renderer(town.cfg, workers, &loads);
  town.plan(&renderer);
  HostFrameSpread warped(counted.cfg);
  counted.plan(nullptr, &warped.banks());  // the same jobs, counted by the host's warps
  warped.set_frame(*counted.frame);
  renderer.start(*town.frame);
  RenderedSpread rendered;
  rendered.set_frame(renderer, loads);
  const WarpbufferBanks banks(4);
  std::size_t jobs = 0, quadrant_jobs = 0;
  std::uint64_t total = 0;
  REQUIRE(counted.frame->job.nodes.size() == town.frame->job.nodes.size());
  for (std::size_t n = 0; n < town.frame->job.nodes.size(); ++n)
    for (std::size_t j = 0; j < town.frame->job.nodes[n].regions.size();
         ++j) {  // in the nodes' order, not the workers'
      const auto& region = town.frame->job.nodes[n].regions[j];
      REQUIRE(j < counted.frame->job.nodes[n].regions.size());
      const auto& same = counted.frame->job.nodes[n].regions[j];
      REQUIRE(same.region.value == region.region.value);
      REQUIRE(same.quadrant == region.quadrant);
      std::vector<BankLoad> a, b;
      warped.spread(same, banks, a);
      rendered.spread(region, banks, b);
      CHECK(a == b);
      for (const auto& l : b) total += std::accumulate(l.begin(), l.end(), std::uint64_t{0});
      ++jobs;
      quadrant_jobs += region.quadrant >= 0;
    }
  renderer.finish();
  CHECK(jobs >= 4);
  if (allocation == "split") CHECK(quadrant_jobs > 0);
  CHECK(total > 10000);
}
