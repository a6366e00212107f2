// The sample-processor loads the host counts at the counts detail: the bank counter against the
// interleaving it tabulates, and a frame's loads against a count made directly with the kernels,
// tile job by tile job, whole regions and split allocation's quadrants, on any thread count.
#include <catch2/catch.hpp>
#include <numeric>

#include "host/bank_loads.hpp"
#include "host/host_model.hpp"
#include "scenes/scene.hpp"

using namespace we;

TEST_CASE("host: the bank counter puts every location on the processor the interleaving gives it", "[host][loads]") {
  for (int processors : {1, 4, 6, 7, 8})
    for (int x0 : {-5, 0, 3})
      for (int y0 : {-3, 0, 2}) {
        INFO(processors << " processors, origin " << x0 << "," << y0);
        const contract::WarpbufferBanks banks(processors);
        host::BankCounter counter(banks, x0, y0, 13, 11);
        contract::BankLoad load(static_cast<std::size_t>(processors), 0), expected = load;
        counter.count_into(load.data());
        ibrw::SubsampleChannels step;
        step.x = 65536;                   // one location to the right a subsample
        for (int y = -1; y <= 11; ++y) {  // a row above and one below the counter: not counted
          ibrw::SubsampleChannels p;
          p.x = -65536, p.y = y * 65536;
          counter.span<true>(p, step, 15);  // from a column left of it to one right of it
          for (int x = 0; x < 13 && y >= 0 && y < 11; ++x)
            ++expected[static_cast<std::size_t>(banks.of(x0 + x, y0 + y))];
        }
        CHECK(load == expected);
      }
}

namespace {

// The reference count: a sink with the extent of a warpbuffer laid out for the job (prepare), each
// subsample's processor asked of the interleaving itself.
struct ReferenceSink {
  const contract::WarpbufferBanks& banks;
  const ibrw::Warpbuffer& wb;
  contract::BankLoad load;
  int x0() const { return wb.x0(); }
  int y0() const { return wb.y0(); }
  int width() const { return wb.width(); }
  int height() const { return wb.height(); }
  template <bool, class Channels>
  void span(Channels p, const Channels& d, int n) {
    for (int k = 0; k < n; ++k, p += d) {
      const int lx = p.x >> 16, ly = p.y >> 16;
      if (lx >= 0 && ly >= 0 && lx < wb.width() && ly < wb.height())
        ++load[static_cast<std::size_t>(banks.of(wb.x0() + lx, wb.y0() + ly))];
    }
  }
};

}  // namespace

TEST_CASE("host: each tile job's loads are its warp's subsamples in its job's warpbuffer, for any thread count",
          "[host][loads][allocation][determinism]") {
  const char* allocation = GENERATE("static", "split");
  const int processors = GENERATE(4, 6);
  INFO(allocation << ", " << processors << " processors");
  const scenes::Scene town = scenes::Scene::open("town", 0.1);
  config::Config cfg;
  cfg.set("scene.name=town");
  cfg.set("scene.scale=0.1");
  cfg.set("output.resolution=200x136");
  cfg.set("region.width=64");
  cfg.set("region.height=64");
  cfg.set("nodes=8");
  cfg.set(std::string("host.allocation=") + allocation);
  config::Config two = cfg;
  cfg.set("sim.threads=1");
  two.set("sim.threads=2");
  const contract::WarpbufferBanks banks(processors);
  const auto kp = host::kernel_params(cfg);
  const auto cameras = host::output_path(cfg, town);
  host::HostModel counted(cfg, town), threaded(two, town), plain(cfg, town);
  ibrw::TileRasterizer raster(kp);
  ibrw::Warpbuffer wb;
  std::size_t jobs = 0, quadrant_jobs = 0;
  std::uint64_t total = 0;
  for (std::size_t f = 0; f < cameras.size(); f += cameras.size() / 4) {
    INFO("frame " << f);
    const host::HostFrame frame = counted.plan(cameras[f], static_cast<int>(f), host::PlanDetail::counted(&banks));
    // Two threads count the same loads; counting them changes nothing else of the plan.
    CHECK(threaded.plan(cameras[f], static_cast<int>(f), host::PlanDetail::counted(&banks)).loads.counts ==
          frame.loads.counts);
    const host::HostFrame without = plain.plan(cameras[f], static_cast<int>(f), host::PlanDetail::counted());
    CHECK(without.loads.processors == 0);
    CHECK(without.figures.subsamples == frame.figures.subsamples);
    CHECK(without.figures.rendered_nowhere == frame.figures.rendered_nowhere);
    CHECK(without.figures.predicted_imbalance == frame.figures.predicted_imbalance);
    REQUIRE(frame.loads.processors == processors);
    const auto whole = ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp, 64, 64);
    const auto quarters = ibrw::RegionLayout::of(frame.camera.width(), frame.camera.height(), kp, 32, 32);
    for (std::size_t n = 0; n < frame.job.nodes.size(); ++n)
      for (const contract::RegionJob& job : frame.job.nodes[n].regions) {
        const int rx = job.region.value % whole.columns(), ry = job.region.value / whole.columns(), q = job.quadrant;
        if (q < 0)
          whole.prepare(wb, rx, ry);
        else
          quarters.prepare(wb, 2 * rx + q % 2, 2 * ry + q / 2);
        ++jobs;
        quadrant_jobs += q >= 0;
        for (std::size_t k = 0; k < job.tiles.size(); ++k) {
          INFO("node " << n << ", region " << job.region.value << " quadrant " << q << ", tile job " << k);
          const host::SelectedPrimitive& p = frame.primitives[job.tiles[k].primitive];
          const ibrw::DepthImage& img = *frame.images.at(p.image);
          raster.warp(img, p.tile, ibrw::WarpTransform::between(img.camera, frame.camera, kp.supersampling), p.mask);
          ReferenceSink ref{banks, wb, contract::BankLoad(static_cast<std::size_t>(processors), 0)};
          raster.rasterize(ref);
          const std::uint64_t* got = frame.loads.of(job, k);
          CHECK(contract::BankLoad(got, got + processors) == ref.load);
          total += std::accumulate(ref.load.begin(), ref.load.end(), std::uint64_t{0});
        }
      }
  }
  CHECK(jobs > 20);
  CHECK(total > 100000);
  if (std::string(allocation) == "split") CHECK(quadrant_jobs > 0);
}
