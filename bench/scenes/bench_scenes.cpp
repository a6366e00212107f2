// Benchmark: the town's generation of one cell at the paper's sampling rate (scale 1: eight
// panoramas of six 1024 x 1024 faces), ray casting alone and with the EXR cache writes; rays/s.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "scenes/depth_image_io.hpp"
#include "scenes/scene.hpp"

namespace {

using we::scenes::Scene;

double scale_arg(const benchmark::State& state) { return static_cast<double>(state.range(0)) / 100.0; }

// Ray casting only: the BVH build and the 48 faces of the first cell, kept in memory.
void BM_TownCellRayCast(benchmark::State& state) {
  const Scene town = Scene::open("town", scale_arg(state));
  const auto& cell = town.cell(0);
  double rays = 0;
  for (auto _ : state) {
    we::scenes::RayCaster caster(we::scenes::generate({"town", scale_arg(state), {}}).mesh);
    for (auto i : cell.images) {
      const auto img = caster.render(town.image_camera(i));
      benchmark::DoNotOptimize(img.depth.data());
      rays += static_cast<double>(img.depth.size());
    }
  }
  state.counters["rays/s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  state.counters["faces"] = static_cast<double>(cell.images.size());
}

// What `warpengine-sim scene generate` does for a cell: ray cast and write each face to the cache.
void BM_TownCellGenerate(benchmark::State& state) {
  const auto cache = std::filesystem::temp_directory_path() / ("we-bench-scenes-" + std::to_string(::getpid()));
  ::setenv("WARPENGINE_CACHE", cache.c_str(), 1);
  double rays = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(cache);
    const Scene town = Scene::open("town", scale_arg(state));
    state.ResumeTiming();
    const auto& images = town.cell(0).images;
    town.generate(images);
    for (auto i : images) rays += town.image_camera(i).width() * static_cast<double>(town.image_camera(i).height());
  }
  std::filesystem::remove_all(cache);
  state.counters["rays/s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
}

// Writing and reading back one 1024 x 1024 face (the cache's share of generation).
void BM_FaceWriteRead(benchmark::State& state) {
  const Scene town = Scene::open("town", 1);
  we::scenes::RayCaster caster(we::scenes::generate({"town", 1, {}}).mesh);
  const auto img = caster.render(town.image_camera(0));
  const auto file = std::filesystem::temp_directory_path() / ("we-bench-face-" + std::to_string(::getpid()) + ".exr");
  for (auto _ : state) {
    we::scenes::write_depth_image(file.string(), img);
    if (state.range(0)) benchmark::DoNotOptimize(we::scenes::read_depth_image(file.string()).depth.data());
  }
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
  std::filesystem::remove(file);
}

}  // namespace

BENCHMARK(BM_FaceWriteRead)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
// Argument: the scale in hundredths (100: the paper's rate, 1K x 1K faces for VGA at 70 degrees).
BENCHMARK(BM_TownCellRayCast)->Arg(100)->Arg(25)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_TownCellGenerate)->Arg(100)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
