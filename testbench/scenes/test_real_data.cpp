// Real captured data through `warpengine-sim render` as a user runs it: the Middlebury "Aloe"
// stereo pair that Debian's opencv-doc ships (scenes/real/). The left photograph with its
// ground-truth disparity, warped to the right camera, is judged against the right photograph;
// the WarpEngine's forward rasterization must cover more of it than the splat baseline's point
// warp, with no more error over the pixels covered. Skipped, saying why, without the package
// (scripts/bootstrap installs it); CTest's real_data_aloe.
#include <fmt/format.h>
#include <stb/stb_image.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "common/process.hpp"
#include "scenes/import.hpp"
#include "test_util.hpp"

using we::test::run_process;
using we::test::sim;
using namespace we;

namespace {
const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

bool have_aloe() {
  for (const char* f : {"aloeL.jpg", "aloeR.jpg", "aloeGT.png"})
    if (!std::filesystem::is_regular_file(kData + f)) {
      std::printf("skipped: %s%s is not there (Debian's opencv-doc package; scripts/bootstrap installs it)\n",
                  kData.c_str(), f);
      return false;
    }
  return true;
}

struct Figures {
  double covered = 0, psnr_covered = 0, psnr_all = 0;
};

// `render` of the Aloe scene's frame (0: the left camera, 1: the right) with `method`, against
// the frame's photograph: the covered fraction and PSNR over the covered pixels and over all.
Figures render(const scenes::test::TempDir& dir, int frame, const std::string& method) {
  const auto r =
      run_process(fmt::format("{} render -c scenes/real/aloe.config.yaml --frame {} --set "
                              "reconstruction.method={} -o {}",
                              sim, frame, method, dir.file(method + std::to_string(frame))));
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const auto number_after = [&](const std::string& what, std::size_t from) {
    const std::size_t at = r.out.find(what, from);
    REQUIRE(at != std::string::npos);
    return std::stod(r.out.substr(at + what.size()));
  };
  Figures f;
  f.psnr_all = number_after("PSNR ", 0);
  f.covered = number_after("over the ", 0);
  f.psnr_covered = number_after("PSNR ", r.out.find("covered"));
  std::printf("aloe frame %d, %s: covered %.4f, PSNR covered %.2f dB, all %.2f dB\n", frame, method.c_str(), f.covered,
              f.psnr_covered, f.psnr_all);
  return f;
}
}  // namespace

TEST_CASE("real data: the Aloe pair's disparity becomes depth fx baseline / d, unknown a hole", "[.real]") {
  if (!have_aloe()) return;
  const ibrw::DepthImage img = scenes::read_rgbd_frame("scenes/real/aloe-left.yaml");
  int w = 0, h = 0, n = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> gt(stbi_load((kData + "aloeGT.png").c_str(), &w, &h, &n, 1),
                                                     stbi_image_free);
  REQUIRE(gt);
  REQUIRE(img.camera.width() == w);
  REQUIRE(img.camera.height() == h);
  std::size_t holes = 0, checked = 0;
  for (std::size_t p = 0; p < img.depth.size(); p += 7) {
    const int d = gt.get()[p];
    if (d == 0) {
      CHECK(std::isnan(img.depth[p]));
      ++holes;
    } else {
      CHECK(img.depth[p] == Approx(3740.0 * 0.16 / d).epsilon(1e-6));
      ++checked;
    }
  }
  CHECK(holes > 0);
  CHECK(checked > 100000);
  // The right camera is the left moved by the baseline along its x: a pixel's image there is its
  // disparity to the left (x_R = x_L - d), so each depth puts its pixel at the disparity's place.
  const ibrw::Intrinsics k = img.camera.intrinsics();
  CHECK(k.cx == 641.0);  // OpenCV's 640.5, the centre of 1282 pixels, as ours
}

TEST_CASE("real data: forward rasterization covers more of the right photograph than the point warp, no worse",
          "[.real]") {
  if (!have_aloe()) return;
  scenes::test::TempDir dir;
  const Figures forward = render(dir, 1, "forward"), splat = render(dir, 1, "splat");
  CHECK(forward.covered > splat.covered);
  CHECK(forward.psnr_covered >= splat.psnr_covered);
  // Not warping at all (the left camera's frame against the right photograph) is worse than both.
  scenes::test::TempDir unwarped_dir;
  const auto r =
      run_process(fmt::format("{} render -c scenes/real/aloe.config.yaml --frame 0 --truth {}aloeR.jpg -o {}", sim,
                              kData, unwarped_dir.file("r")));
  REQUIRE(r.exit_code == 0);
  const double unwarped = std::stod(r.out.substr(r.out.find("PSNR ", r.out.find("covered")) + 5));
  std::printf("aloe unwarped: PSNR covered %.2f dB\n", unwarped);
  CHECK(splat.psnr_covered > unwarped);
  // The identity warp (frame 0, the left camera) reproduces the left photograph where it has depth.
  const Figures identity = render(dir, 0, "forward");
  CHECK(identity.covered > 0.95);
  CHECK(identity.psnr_covered > forward.psnr_covered);
}
