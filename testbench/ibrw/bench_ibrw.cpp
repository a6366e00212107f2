// Google Benchmark of the warp array's kernels: tile warp, forward rasterization into a region's
// warpbuffer, reconstruction; samples/s and subsamples/s, one thread and two (not a CTest test).
#include <benchmark/benchmark.h>

#include <vector>

#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/warpbuffer.hpp"
#include "synthetic.hpp"

using namespace we::ibrw;

namespace {

// A ground plane seen by a 512x512 reference camera and by a desired camera whose first 128x128
// region the chosen tiles cover: a magnification that gives the paper's n of about 8.
struct Setup {
  DepthImage ref;
  Camera desired;
  KernelParams params;
  WarpTransform w;
  RegionLayout layout;
  std::vector<TileCoord> tiles;  // those whose box meets region (0, 0)
  double n = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    const test::Scene scene = test::ground_plane();
    s.ref = test::render_analytic(scene, Camera::look_at(512, 512, 90, {0, 0, 3}, {3, 0, 0}), 0.5);
    s.desired = Camera::look_at(256, 256, 52, {0.4, 0.1, 2.8}, {3.2, 0.2, 0});
    s.w = WarpTransform::between(s.ref.camera, s.desired, s.params.supersampling);
    s.layout = RegionLayout::of(s.desired.width(), s.desired.height(), s.params);
    const WarpbufferBox core = s.layout.core(0, 0);
    TileRasterizer r(s.params);
    std::int64_t samples = 0, subsamples = 0;
    for (int j0 = 0; j0 < s.ref.height(); j0 += 16)
      for (int i0 = 0; i0 < s.ref.width(); i0 += 16) {
        const TileCoord t{i0, j0, 16};
        const WarpbufferBox b = frustum_box(tile_frustum(s.ref, t, s.params), s.w, s.params,
                                            s.layout.width_locations(), s.layout.height_locations());
        if (b.empty() || b.x1 <= core.x0 || b.x0 >= core.x1 || b.y1 <= core.y0 || b.y0 >= core.y1) continue;
        s.tiles.push_back(t);
        const TileWarpCounts c = r.warp(s.ref, t, s.w);
        samples += c.samples;
        subsamples += c.subsamples;
      }
    s.n = double(subsamples) / double(samples);
    return s;
  }();
  return s;
}

void set_counters(benchmark::State& state, std::int64_t samples, std::int64_t subsamples) {
  using benchmark::Counter;
  state.counters["samples/s"] = Counter(double(samples), Counter::kIsRate);
  state.counters["subsamples/s"] = Counter(double(subsamples), Counter::kIsRate);
  state.counters["subsamples/s/thread"] = Counter(double(subsamples), Counter::kIsRate | Counter::kAvgThreads);
  state.counters["n"] = Counter(setup().n, Counter::kAvgThreads);
  state.counters["tiles"] = Counter(double(setup().tiles.size()), Counter::kAvgThreads);
}

// The warp array's whole job on a region's bin: warp each tile, rasterize it into the warpbuffer.
void BM_WarpAndRasterize(benchmark::State& state) {
  const Setup& s = setup();
  TileRasterizer r(s.params);  // per thread: its own scratch and warpbuffer
  Warpbuffer wb;
  std::int64_t samples = 0, subsamples = 0;
  for (auto _ : state) {
    state.PauseTiming();  // the region accumulator clears on swap, not the warp array
    s.layout.prepare(wb, 0, 0);
    state.ResumeTiming();
    for (const TileCoord& t : s.tiles) {
      const TileWarpCounts c = r.warp(s.ref, t, s.w);
      r.rasterize(wb);
      samples += c.samples;
      subsamples += c.subsamples;
    }
    benchmark::DoNotOptimize(wb.arrivals());
  }
  set_counters(state, samples, subsamples);
}

// Forward rasterization alone: tiles warped beforehand, one rasterizer each.
void BM_Rasterize(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<TileRasterizer> warped(s.tiles.size(), TileRasterizer(s.params));
  std::int64_t per_pass_samples = 0, per_pass = 0;
  for (std::size_t k = 0; k < s.tiles.size(); ++k) {
    const TileWarpCounts c = warped[k].warp(s.ref, s.tiles[k], s.w);
    per_pass_samples += c.samples;
    per_pass += c.subsamples;
  }
  Warpbuffer wb;
  std::int64_t samples = 0, subsamples = 0;
  for (auto _ : state) {
    state.PauseTiming();
    s.layout.prepare(wb, 0, 0);
    state.ResumeTiming();
    for (const TileRasterizer& r : warped) r.rasterize(wb);
    samples += per_pass_samples;
    subsamples += per_pass;
    benchmark::DoNotOptimize(wb.arrivals());
  }
  set_counters(state, samples, subsamples);
}

// The warp alone (footprint, quad setup): samples/s.
void BM_Warp(benchmark::State& state) {
  const Setup& s = setup();
  TileRasterizer r(s.params);
  std::int64_t samples = 0, subsamples = 0;
  for (auto _ : state)
    for (const TileCoord& t : s.tiles) {
      const TileWarpCounts c = r.warp(s.ref, t, s.w);
      samples += c.samples;
      subsamples += c.subsamples;
    }
  set_counters(state, samples, subsamples);
}

// Reconstruction of one region (128 x 128 pixels) from a filled warpbuffer.
void BM_Reconstruct(benchmark::State& state) {
  const Setup& s = setup();
  TileRasterizer r(s.params);
  Warpbuffer wb;
  s.layout.prepare(wb, 0, 0);
  for (const TileCoord& t : s.tiles) {
    r.warp(s.ref, t, s.w);
    r.rasterize(wb);
  }
  RegionReconstructor recon(s.params);
  Image out(s.desired.width(), s.desired.height());
  std::int64_t pixels = 0;
  for (auto _ : state) pixels += recon.reconstruct(wb, s.layout, 0, 0, out).pixels;
  state.counters["pixels/s"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_WarpAndRasterize)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Rasterize)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Warp)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Reconstruct)->Threads(1)->UseRealTime();

BENCHMARK_MAIN();
