// An RGB-D frame through `warpengine-sim render` as a user meets it: OpenCV's intrinsics converted
// (the identity warp gives back the frame's own colour image), and unmeasured depth left out.
#include <cmath>
#include <fstream>

#include <catch2/catch.hpp>

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>

#include "common/process.hpp"
#include "model/ibrw/metrics.hpp"
#include "scenes/import.hpp"
#include "test_files.hpp"

using Catch::Matchers::Contains;
using we::test::lines;
using we::test::run_process;
using namespace we;
using namespace we::scenes::test;

namespace {
const std::string sim = WE_SIM_EXE;
constexpr int kW = 64, kH = 48;  // fx = fy = 32: a 90-degree field of view

// A textured plane tilted away from the camera at 2 to 2.9 m, seen from the origin along world +y,
// its intrinsics written in `convention` (OpenCV's centre of the image, (31.5, 23.5), by default);
// `hole`: a 12 x 12 block of red pixels with no depth measured, in the middle.
void write_frame(const TempDir& dir, const std::string& convention = "", bool hole = false) {
  std::vector<unsigned char> rgb(kW * kH * 3);
  std::vector<std::uint16_t> depth(kW * kH);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const std::size_t p = std::size_t(j) * kW + i;
      const bool unmeasured = hole && std::abs(i - 32) < 6 && std::abs(j - 24) < 6;
      rgb[3 * p] = unmeasured ? 255 : static_cast<unsigned char>(30 + 25 * std::sin(0.7 * i));
      rgb[3 * p + 1] = unmeasured ? 0 : static_cast<unsigned char>(140 + 70 * std::sin(0.9 * i + 0.5 * j));
      rgb[3 * p + 2] = unmeasured ? 0 : static_cast<unsigned char>(130 + 80 * std::cos(0.6 * j + 0.3 * i));
      depth[p] = unmeasured ? 0 : static_cast<std::uint16_t>(2000 + 10 * i + 5 * j);
    }
  stbi_write_png(dir.file("color.png").c_str(), kW, kH, 3, rgb.data(), kW * 3);
  write_png16(dir.file("depth.png"), kW, kH, depth);
  std::ofstream(dir.file("frame.yaml")) << "color: color.png\ndepth: depth.png\n"
                                           "intrinsics: {fx: 32, fy: 32, cx: 31.5, cy: 23.5}\n"
                                        << convention << "pose: [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]\n";
  std::ofstream(dir.file("scene.yaml")) << "name: kinect\nimages:\n  - {name: k, file: frame.yaml}\n"
                                           "paths:\n  - name: typ\n    keyframes:\n"
                                           "      - {t: 0 s, eye: [0.3, 0, 0], target: [0.3, 1, 0]}\n"
                                           "      - {t: 1 s, eye: [0.3, 0, 0], target: [0.3, 1, 0]}\n";
}

const std::string kOutput = fmt::format(" --set output.resolution={}x{} --set output.fov=90deg", kW, kH);

// A frame's colour, from the EXR render and run write.
ibrw::Image read_frame(const std::string& exr) {
  Imf::RgbaInputFile file(exr.c_str());
  Imf::Array2D<Imf::Rgba> px(kH, kW);
  file.setFrameBuffer(&px[0][0], 1, kW);
  file.readPixels(0, kH - 1);
  ibrw::Image img(kW, kH);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) img.at(i, j) = {float(px[j][i].r), float(px[j][i].g), float(px[j][i].b)};
  return img;
}

// `render --no-truth` of the frame's scene from a camera at (x, 0, 0) looking along +y, at the
// frame's size and field of view: the rendered image, read back from render.exr.
ibrw::Image render(const TempDir& dir, double x, const std::string& args = "") {
  const std::string out = dir.file("render");
  const auto r = run_process(sim + " render --no-truth --set scene.name=" + dir.file("scene.yaml") + kOutput +
                             fmt::format(" --eye {},0,0 --target {},1,0", x, x) + args + " -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return read_frame(out + "/render.exr");
}
}  // namespace

TEST_CASE("rgbd cli: a frame in OpenCV's convention warps at its own camera to its own colour image", "[scenes][rgbd][cli]") {
  TempDir dir;
  for (const std::string convention : {"", "convention: opencv\n"}) {
    write_frame(dir, convention);
    const double p = ibrw::psnr(render(dir, 0), scenes::read_rgbd_frame(dir.file("frame.yaml")).color);
    INFO(convention << "PSNR " << p << " dB");
    CHECK(p >= 45);
  }
  // The same numbers read as ours put the principal point half a pixel off: the warp resamples.
  write_frame(dir, "convention: pixel_corner\n");
  const double off = ibrw::psnr(render(dir, 0), scenes::read_rgbd_frame(dir.file("frame.yaml")).color);
  INFO("PSNR " << off << " dB");
  CHECK(off < 40);
  write_frame(dir, "convention: centres\n");
  const auto r = run_process(sim + " render --no-truth --set scene.name=" + dir.file("scene.yaml") + " --eye 0,0,0 --target 0,1,0");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains(dir.file("frame.yaml") + ":4: convention: 'centres' is not a camera convention"));
}

// Unmeasured depth is a hole: from a camera moved 0.3 m sideways (the plane's samples move about 4
// pixels, sky would not move at all), no pixel shows the unmeasured block's red, whole tiles or
// segments, golden renderer or engine (the host's tile boxes and bins). Taken as sky (+inf), as it
// was, 93 of the block's 121 pixels stayed red (all 121 at the identity).
TEST_CASE("rgbd cli: depth 0 drops the sample: no ghost of its colour from a moved camera", "[scenes][rgbd][cli]") {
  TempDir dir;
  write_frame(dir, "", true);
  const auto red = [](const ibrw::Image& img) {
    std::size_t n = 0;
    for (const glm::vec3& c : img.rgb) n += c.r > 0.5f && c.g < 0.1f && c.b < 0.1f;
    return n;
  };
  CHECK(red(render(dir, 0)) == 0);  // the identity: the hole is filled from the plane around it
  for (const char* mode : {"vfc", "vfcts"}) {
    const ibrw::Image img = render(dir, 0.3, std::string(" --set host.mode=") + mode);
    INFO(mode);
    CHECK(red(img) == 0);
    CHECK(img.at(60, 24).g > 0.1f);  // the plane is there
  }
  // The engine's first frame of the path (0.3 m aside); then from the frame written out as an EXR
  // (scene generate -o), which keeps its holes as NaN and gives the host tile records.
  REQUIRE(run_process(sim + " scene generate " + dir.file("scene.yaml") + " --all -o " + dir.file("exr")).exit_code == 0);
  for (const char* scene : {"scene.yaml", "exr"}) {
    const auto r = run_process(sim + " run --no-truth --set sim.frames=1 --set sim.trace=false --set host.mode=vfcts" +
                               " --set scene.name=" + dir.file(scene) + kOutput + " -o " + dir.file("run"));
    INFO(scene << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(red(read_frame(dir.file("run/frames/0000.exr"))) == 0);
  }
}

// A photograph of the view as the truth (--truth): PSNR and SSIM over every pixel and over those
// the warp covered. At the identity the unmeasured block is the frame's only hole: the hole filling
// paints it with the plane where the photograph is red, so only the covered pixels match.
TEST_CASE("rgbd cli: render --truth compares with a photograph, over all pixels and the covered", "[scenes][rgbd][cli]") {
  TempDir dir;
  write_frame(dir, "", true);
  const std::string args = " render --set scene.name=" + dir.file("scene.yaml") + kOutput + " --eye 0,0,0 --target 0,1,0";
  auto r = run_process(sim + args + " --truth " + dir.file("color.png") + " -o " + dir.file("t"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto number_after = [&](const std::string& what, std::size_t from = 0) {
    const std::size_t at = r.out.find(what, from);
    REQUIRE(at != std::string::npos);
    return std::stod(r.out.substr(at + what.size()));
  };
  const double all = number_after("PSNR "), covered_fraction = number_after("over the ");
  const double covered = number_after("PSNR ", r.out.find("covered"));
  INFO(r.out);
  CHECK(covered_fraction == Approx(1 - 121.0 / (kW * kH)).margin(1e-4));
  CHECK(covered >= 45);
  CHECK(all < 30);
  CHECK_FALSE(std::filesystem::exists(dir.file("t/truth.png")));
  // An EXR frame is a truth too: the same render against itself, rounded to half there.
  r = run_process(sim + args + " --truth " + dir.file("t/render.exr") + " -o " + dir.file("t2"));
  REQUIRE(r.exit_code == 0);
  CHECK(number_after("PSNR ") > 80);
  stbi_write_png(dir.file("small.png").c_str(), 2, 2, 3, std::vector<unsigned char>(12, 0).data(), 6);
  r = run_process(sim + args + " --truth " + dir.file("small.png"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--truth " + dir.file("small.png") + ": 2x2 pixels; expected the frame's 64x48"));
  r = run_process(sim + args + " --truth " + dir.file("frame.yaml"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains(dir.file("frame.yaml") + ": cannot read"));
}
