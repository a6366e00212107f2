// Google Benchmark of the warp array's kernels: tile box, tile warp, forward rasterization into a
// region's warpbuffer (SIMD and the scalar reference), reconstruction; samples/s and subsamples/s,
// one thread and two (not a CTest test). At exit it prints to stderr what each kernel processed over
// the whole process ("tally KERNEL samples subsamples pixels"), setup included, which
// bench/callgrind.py divides the kernels' instruction counts by.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdio>
#include <vector>

#include "model/ibrw/box.hpp"
#include "model/ibrw/raster.hpp"
#include "model/ibrw/reconstruct.hpp"
#include "model/ibrw/warpbuffer.hpp"
#include "testbench/ibrw/synthetic.hpp"

using namespace we::ibrw;

namespace {

// What each kernel processed in this process, every call counted (the setup's too). Threads sum
// into a LocalTally and add it here once a benchmark run, after the timed loop: an atomic add a tile
// would put one cache line shared by both threads on the hot path of the two-thread runs.
struct Tally {
  std::atomic<std::int64_t> samples{0}, subsamples{0}, pixels{0};
  void add(std::int64_t a, std::int64_t b, std::int64_t c = 0) {
    samples += a;
    subsamples += b;
    pixels += c;
  }
};
Tally tally_box, tally_warp, tally_count, tally_rasterize, tally_reference, tally_reconstruct;

struct LocalTally {
  std::int64_t samples = 0, subsamples = 0;
  void add(const TileWarpCounts& c) {
    samples += c.samples;
    subsamples += c.subsamples;
  }
  void add_to(Tally& t) const { t.add(samples, subsamples); }
};

TileWarpCounts counted_warp(TileRasterizer& r, const DepthImage& ref, const TileCoord& t, const WarpTransform& w,
                            LocalTally& warped) {
  const TileWarpCounts c = r.warp(ref, t, w);
  warped.add(c);
  return c;
}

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
    LocalTally warped;
    std::int64_t samples = 0, subsamples = 0;
    for (int j0 = 0; j0 < s.ref.height(); j0 += 16)
      for (int i0 = 0; i0 < s.ref.width(); i0 += 16) {
        const TileCoord t{i0, j0, 16};
        const WarpbufferBox b = frustum_box(tile_frustum(s.ref, t, s.params), s.w, s.params, s.layout.width_locations(),
                                            s.layout.height_locations());
        tally_box.add(16 * 16, 0);
        if (b.empty() || b.x1 <= core.x0 || b.x0 >= core.x1 || b.y1 <= core.y0 || b.y0 >= core.y1) continue;
        s.tiles.push_back(t);
        const TileWarpCounts c = counted_warp(r, s.ref, t, s.w, warped);
        samples += c.samples;
        subsamples += c.subsamples;
      }
    warped.add_to(tally_warp);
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
  LocalTally warped, rasterized;
  for (auto _ : state) {
    state.PauseTiming();  // the region accumulator clears on swap, not the warp array
    s.layout.prepare(wb, 0, 0);
    state.ResumeTiming();
    for (const TileCoord& t : s.tiles) {
      const TileWarpCounts c = counted_warp(r, s.ref, t, s.w, warped);
      r.rasterize(wb);
      rasterized.add(c);
    }
    benchmark::DoNotOptimize(wb.arrivals());
  }
  warped.add_to(tally_warp);
  rasterized.add_to(tally_rasterize);
  set_counters(state, rasterized.samples, rasterized.subsamples);
}

// Forward rasterization alone: tiles warped beforehand, one rasterizer each; the SIMD path, or
// the scalar reference.
template <bool simd>
void rasterize_alone(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<TileRasterizer> warped(s.tiles.size(), TileRasterizer(s.params));
  LocalTally warp_tally, per_pass_tally;
  for (std::size_t k = 0; k < s.tiles.size(); ++k)
    per_pass_tally.add(counted_warp(warped[k], s.ref, s.tiles[k], s.w, warp_tally));
  warp_tally.add_to(tally_warp);
  const std::int64_t per_pass_samples = per_pass_tally.samples, per_pass = per_pass_tally.subsamples;
  Warpbuffer wb;
  std::int64_t samples = 0, subsamples = 0;
  for (auto _ : state) {
    state.PauseTiming();
    s.layout.prepare(wb, 0, 0);
    state.ResumeTiming();
    for (const TileRasterizer& r : warped) {
      if constexpr (simd)
        r.rasterize(wb);
      else
        r.rasterize_reference(wb);
    }
    samples += per_pass_samples;
    subsamples += per_pass;
    benchmark::DoNotOptimize(wb.arrivals());
  }
  (simd ? tally_rasterize : tally_reference).add(samples, subsamples);
  set_counters(state, samples, subsamples);
}
void BM_Rasterize(benchmark::State& state) { rasterize_alone<true>(state); }
void BM_RasterizeReference(benchmark::State& state) { rasterize_alone<false>(state); }

// The tile box (frustum_box of a precomputed frustum, the host's per-tile work each frame), over
// every tile of the reference image: samples/s.
void BM_Box(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<TileFrustum> frusta;
  for (int j0 = 0; j0 < s.ref.height(); j0 += 16)
    for (int i0 = 0; i0 < s.ref.width(); i0 += 16) frusta.push_back(tile_frustum(s.ref, {i0, j0, 16}, s.params));
  const std::int64_t per_pass = std::int64_t(frusta.size()) * 16 * 16;
  std::int64_t samples = 0;
  for (auto _ : state) {
    for (const TileFrustum& f : frusta)
      benchmark::DoNotOptimize(frustum_box(f, s.w, s.params, s.layout.width_locations(), s.layout.height_locations()));
    samples += per_pass;
  }
  tally_box.add(samples, 0);
  state.counters["samples/s"] = benchmark::Counter(double(samples), benchmark::Counter::kIsRate);
}

// Times `kernel(rasterizer, setup, tile)`, which returns the tile's counts, over the region's tiles;
// adds what it counted to `total`.
template <typename Kernel>
void each_tile(benchmark::State& state, Tally& total, Kernel kernel) {
  const Setup& s = setup();
  TileRasterizer r(s.params);
  LocalTally counted;
  for (auto _ : state)
    for (const TileCoord& t : s.tiles) counted.add(kernel(r, s, t));
  counted.add_to(total);
  set_counters(state, counted.samples, counted.subsamples);
}

// The warp alone (footprint, quad setup): samples/s.
void BM_Warp(benchmark::State& state) {
  each_tile(state, tally_warp,
            [](TileRasterizer& r, const Setup& s, const TileCoord& t) { return r.warp(s.ref, t, s.w); });
}

// The count-only warp (footprint and counts, no quad setup; the `counts` detail's need): samples/s.
void BM_Count(benchmark::State& state) {
  each_tile(state, tally_count,
            [](TileRasterizer& r, const Setup& s, const TileCoord& t) { return r.count(s.ref, t, s.w); });
}

// Reconstruction of one region (128 x 128 pixels) from a filled warpbuffer.
void BM_Reconstruct(benchmark::State& state) {
  const Setup& s = setup();
  TileRasterizer r(s.params);
  Warpbuffer wb;
  s.layout.prepare(wb, 0, 0);
  LocalTally warped, region;
  for (const TileCoord& t : s.tiles) {
    region.add(counted_warp(r, s.ref, t, s.w, warped));
    r.rasterize(wb);
  }
  warped.add_to(tally_warp);
  region.add_to(tally_rasterize);
  const std::int64_t region_samples = region.samples, region_subsamples = region.subsamples;
  RegionReconstructor recon(s.params);
  Image out(s.desired.width(), s.desired.height());
  std::int64_t pixels = 0, passes = 0;
  for (auto _ : state) {
    pixels += recon.reconstruct(wb, s.layout, 0, 0, out).pixels;
    ++passes;
  }
  tally_reconstruct.add(passes * region_samples, passes * region_subsamples, pixels);
  state.counters["pixels/s"] = benchmark::Counter(double(pixels), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_WarpAndRasterize)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Rasterize)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_RasterizeReference)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Box)->Threads(1)->UseRealTime();
BENCHMARK(BM_Warp)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(BM_Count)->Threads(1)->UseRealTime();
BENCHMARK(BM_Reconstruct)->Threads(1)->UseRealTime();

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const std::pair<const char*, Tally*> all[] = {{"box", &tally_box},
                                                {"warp", &tally_warp},
                                                {"count", &tally_count},
                                                {"rasterize", &tally_rasterize},
                                                {"rasterize_reference", &tally_reference},
                                                {"reconstruct", &tally_reconstruct}};
  for (const auto& [name, t] : all)
    std::fprintf(stderr, "tally %s %lld %lld %lld\n", name, (long long)t->samples.load(),
                 (long long)t->subsamples.load(), (long long)t->pixels.load());
  return 0;
}
