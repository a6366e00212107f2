// The engine's image is the golden renderer's, byte for byte, and the run is deterministic.
#include <catch2/catch.hpp>
#include <cstring>

#include "host/frame_renderer.hpp"
#include "host/host_model.hpp"
#include "model/engine/warp_engine.hpp"
#include "model/ibrw/render.hpp"
#include "scenes/scene.hpp"

using namespace we;

namespace {

config::Config small_config(const char* scene, const char* mode) {
  config::Config c;
  c.set(std::string("scene.name=") + scene);
  c.set("scene.scale=0.1");
  c.set("output.resolution=200x136");
  c.set("nodes=3");
  c.set(std::string("host.mode=") + mode);
  return c;
}

// Plans the path's first frames, simulates them with rendering on, and keeps each frame's image.
struct Rendered : contract::FrameSource {
  const config::Config& cfg;
  const scenes::Scene& scene;
  host::HostModel host;
  std::vector<ibrw::Camera> cameras;
  std::size_t next_frame = 0;
  std::unique_ptr<host::HostFrame> frame;
  std::unique_ptr<host::FrameRenderer> renderer;
  std::vector<ibrw::Image> images;
  std::vector<std::vector<const ibrw::DepthImage*>> refs;

  int threads = 1;  // the renderer's workers

  Rendered(const config::Config& c, const scenes::Scene& s, int frames, int workers = 1)
      : cfg(c), scene(s), host(c, s), threads(workers) {
    const auto path = s.path_cameras(c.text("scene.path"));
    for (int i = 0; i < frames; ++i)
      cameras.push_back(host::output_camera(c, path[std::size_t(i) * (path.size() - 1) / std::size_t(frames)]));
  }
  const contract::FrameJob* next() override {
    if (next_frame >= cameras.size()) return nullptr;
    renderer.reset();
    renderer = std::make_unique<host::FrameRenderer>(cfg, threads);  // its first pass counts the frame
    frame = std::make_unique<host::HostFrame>(
        host.plan(cameras[next_frame], int(next_frame), host::PlanDetail::rendered(*renderer)));
    ++next_frame;
    renderer->start(*frame);
    return &frame->job;
  }
  void done(const contract::FrameJob&, double) override {
    renderer->finish();
    images.push_back(renderer->image());
  }
};

bool same_bytes(const ibrw::Image& a, const ibrw::Image& b) {
  return a.width == b.width && a.height == b.height &&
         std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * sizeof(a.rgb[0])) == 0;
}

void check_against_golden(const char* scene_name, const char* mode, int workers) {
  const config::Config cfg = small_config(scene_name, mode);
  const scenes::Scene scene = scenes::Scene::open(cfg.text("scene.name"), cfg.real("scene.scale"));
  Rendered run(cfg, scene, 3, workers);
  model::simulate(cfg, run);
  REQUIRE(run.images.size() == 3);
  const ibrw::RenderParams rp = host::render_params(cfg);
  for (std::size_t f = 0; f < run.cameras.size(); ++f) {
    std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
    std::vector<const ibrw::DepthImage*> refs;
    for (std::size_t i : scene.images_for(run.cameras[f].center())) {
      held.push_back(scene.image(i));
      refs.push_back(held.back().get());
    }
    const auto golden = ibrw::render_golden(refs, run.cameras[f], rp);
    INFO(scene_name << " " << mode << " frame " << f);
    CHECK(same_bytes(run.images[f], golden.image));
  }
}

}  // namespace

TEST_CASE("run: the engine's frames are the golden renderer's byte for byte (town, vfc)", "[run][golden]") {
  check_against_golden("town", "vfc", 1);
}

TEST_CASE("run: the engine's frames are the golden renderer's byte for byte (helicopter, vfcts, two render workers)",
          "[run][golden]") {
  check_against_golden("helicopter", "vfcts", 2);
}

TEST_CASE("run: two engines on one config, rendering on one and on two workers, give identical stats and images",
          "[run][determinism]") {
  const config::Config cfg = small_config("town", "vfc");
  const scenes::Scene scene = scenes::Scene::open(cfg.text("scene.name"), cfg.real("scene.scale"));
  Rendered a(cfg, scene, 2, 1), b(cfg, scene, 2, 2);
  tlm::tlm_global_quantum::instance().set(sc_core::sc_time(1, sc_core::SC_US));
  const auto p = model::EngineParams::from(cfg);
  model::WarpEngine ea("first", p, a), eb("second", p, b);
  sc_core::sc_start();
  REQUIRE(ea.stats().size() == 2);
  REQUIRE(eb.stats().size() == 2);
  for (std::size_t f = 0; f < 2; ++f) {
    CHECK(ea.stats()[f].frame_time_s == eb.stats()[f].frame_time_s);
    CHECK(ea.stats()[f].host_tiles == eb.stats()[f].host_tiles);
    CHECK(ea.stats()[f].bottleneck == eb.stats()[f].bottleneck);
    CHECK(same_bytes(a.images[f], b.images[f]));
  }
}
