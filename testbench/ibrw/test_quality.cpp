// Issue 4's quality criterion on the built-in scenes, at a small scale so that CI can afford it:
// forward rasterization beats the splat baseline in PSNR against the ray-cast truth on the frames
// of the room's `typ` path where it used to lose (two panoramas sampling one surface at different
// rates; see KernelParams::density_bias). The scene is ray cast into the test cache at half the
// paper's sampling rate and the output is 360x243 (VGA's 720x486 halved), so the reference-to-output
// sampling ratio is the one of the full-size run.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <memory>

#include "model/ibrw/metrics.hpp"
#include "model/ibrw/render.hpp"
#include "scenes/scene.hpp"

using namespace we;

namespace {

struct Quality {
  double psnr = 0, holes = 0;
};

// The path's frame at 30 Hz as output.fov = 70 deg sees it at width x height.
ibrw::Camera output_camera(const ibrw::Camera& path_camera, int width, int height) {
  const double f = 0.5 * width / std::tan(0.5 * 70.0 * M_PI / 180.0);
  return ibrw::Camera(width, height, ibrw::Intrinsics{f, f, 0.5 * width, 0.5 * height}, path_camera.rotation(),
                      path_camera.center());
}

Quality render(const scenes::Scene& scene, const ibrw::Camera& camera, const ibrw::Image& truth,
               ibrw::Reconstruction method) {
  std::vector<std::shared_ptr<const ibrw::DepthImage>> held;
  std::vector<const ibrw::DepthImage*> refs;
  for (std::size_t i : scene.images_for(camera.center())) {
    held.push_back(scene.image(i));
    refs.push_back(held.back().get());
  }
  ibrw::RenderParams p;
  p.kernel.reconstruction = method;
  p.threads = 2;
  const ibrw::RenderResult r = ibrw::render_golden(refs, camera, p);
  return {ibrw::psnr(r.image, truth), r.stats.hole_fraction};
}

}  // namespace

TEST_CASE("ibrw quality: forward beats splat on the room's typ frames 144 and 168 (scale 0.5)", "[ibrw][quality]") {
  const scenes::Scene scene = scenes::Scene::open("room", 0.5);
  const auto path = scene.path_cameras("typ", 30);
  for (int frame : {144, 168}) {
    REQUIRE(std::size_t(frame) < path.size());
    const ibrw::Camera camera = output_camera(path[std::size_t(frame)], 360, 243);
    const ibrw::Image truth = scene.ground_truth(camera, 2).color;
    const Quality fwd = render(scene, camera, truth, ibrw::Reconstruction::forward);
    const Quality splat = render(scene, camera, truth, ibrw::Reconstruction::splat);
    std::printf("room frame %d: PSNR forward %.3f dB, splat %.3f dB; holes forward %.4f, splat %.4f\n", frame, fwd.psnr,
                splat.psnr, fwd.holes, splat.holes);
    CHECK(fwd.psnr > splat.psnr);
    CHECK(fwd.holes < splat.holes);
  }
}
