// An RGB-D frame through `warpengine-sim render` as a user meets it: OpenCV's intrinsics converted
// (the identity warp gives back the frame's own colour image), and unmeasured depth left out.
#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <sstream>

#include "common/process.hpp"
#include "model/ibrw/metrics.hpp"
#include "scenes/import.hpp"
#include "scenes/png_image.hpp"
#include "scenes/scene.hpp"
#include "test_files.hpp"

using Catch::Matchers::Contains;
using we::test::lines;
using we::test::run_process;
using we::test::sim;
using we::test::slurp;
using namespace we;
using namespace we::scenes::test;

namespace {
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
                                        << convention
                                        << "pose: [[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]]\n";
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

TEST_CASE("rgbd cli: a frame in OpenCV's convention warps at its own camera to its own colour image",
          "[scenes][rgbd][cli]") {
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
  const auto r = run_process(sim + " render --no-truth --set scene.name=" + dir.file("scene.yaml") +
                             " --eye 0,0,0 --target 0,1,0");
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
  REQUIRE(run_process(sim + " scene generate " + dir.file("scene.yaml") + " --all -o " + dir.file("exr")).exit_code ==
          0);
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
TEST_CASE("rgbd cli: render --truth compares with a photograph, over all pixels and the covered",
          "[scenes][rgbd][cli]") {
  TempDir dir;
  write_frame(dir, "", true);
  const std::string args =
      " render --set scene.name=" + dir.file("scene.yaml") + kOutput + " --eye 0,0,0 --target 0,1,0";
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

namespace {
// A frame in OpenCV's own pose, the identity (looking down world +z, y down its image), and a
// calibration of its own: fx != fy, the principal point off the centre.
const std::string kCalibration = "40 36 28.5 20.5";
void write_opencv_frame(const TempDir& dir) {
  std::vector<unsigned char> rgb(kW * kH * 3);
  std::vector<std::uint16_t> depth(kW * kH);
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      const std::size_t p = std::size_t(j) * kW + i;
      rgb[3 * p] = static_cast<unsigned char>(30 + 25 * std::sin(0.7 * i));
      rgb[3 * p + 1] = static_cast<unsigned char>(140 + 70 * std::sin(0.9 * i + 0.5 * j));
      rgb[3 * p + 2] = static_cast<unsigned char>(130 + 80 * std::cos(0.6 * j + 0.3 * i));
      depth[p] = static_cast<std::uint16_t>(2000 + 10 * i + 5 * j);
    }
  stbi_write_png(dir.file("color.png").c_str(), kW, kH, 3, rgb.data(), kW * 3);
  write_png16(dir.file("depth.png"), kW, kH, depth);
  std::ofstream(dir.file("frame.yaml")) << "color: color.png\ndepth: depth.png\n"
                                           "intrinsics: {fx: 40, fy: 36, cx: 28.5, cy: 20.5}\n"
                                           "pose: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n";
  std::ofstream(dir.file("scene.yaml")) << "name: opencv\nimages:\n  - {name: k, file: frame.yaml}\n"
                                           "paths:\n  - name: typ\n    keyframes:\n"
                                           "      - {t: 0 s, eye: [0, 0, 0], target: [0, 0, 1], up: [0, -1, 0]}\n"
                                           "      - {t: 1 s, eye: [0, 0, 0], target: [0, 0, 1], up: [0, -1, 0]}\n";
}
}  // namespace

// The camera of a real frame reproduced exactly: its pose as look-at with an up, or as its
// rotation, and its calibration as output.intrinsics; then the warp at its own camera gives back
// its colour image. The default output camera (90 degrees, centred) does not.
TEST_CASE("rgbd cli: a camera down +z with up -y is the identity rotation and given intrinsics reproduce the frame",
          "[scenes][rgbd][cli]") {
  TempDir dir;
  write_opencv_frame(dir);
  const std::string base =
      " --no-truth --set scene.name=" + dir.file("scene.yaml") + fmt::format(" --set output.resolution={}x{}", kW, kH);
  const std::string calibrated = base + " --set output.intrinsics='" + kCalibration + "'";
  const auto render_with = [&](const std::string& args, const std::string& out) {
    const auto r = run_process(sim + " render" + args + " -o " + dir.file(out));
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return read_frame(dir.file(out + "/render.exr"));
  };
  const ibrw::Image up = render_with(calibrated + " --eye 0,0,0 --target 0,0,1 --up 0,-1,0", "up");
  const ibrw::Image rot = render_with(calibrated + " --eye 0,0,0 --rotation 1,0,0,0,1,0,0,0,1", "rot");
  const ibrw::Image path = render_with(calibrated + " --frame 0", "path");
  CHECK(up.rgb == rot.rgb);
  CHECK(path.rgb == rot.rgb);
  const ibrw::Image color = scenes::read_rgbd_frame(dir.file("frame.yaml")).color;
  const double reproduced = ibrw::psnr(rot, color);
  const double centred = ibrw::psnr(render_with(base + " --set output.fov=90deg --frame 0", "fov"), color);
  INFO("calibrated " << reproduced << " dB, centred 90 degrees " << centred << " dB");
  CHECK(reproduced >= 45);
  CHECK(centred < 30);
}

TEST_CASE("rgbd cli: an up along the view is refused, naming the camera, in one line", "[scenes][rgbd][cli]") {
  TempDir dir;
  write_opencv_frame(dir);
  const std::string base =
      sim + " render --no-truth --set scene.name=" + dir.file("scene.yaml") + " -o " + dir.file("o");
  auto r = run_process(base + " --eye 0,0,0 --target 0,0,1");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("the camera --eye 0,0,0 --target 0,0,1: up (0, 0, 1) is parallel to the view direction "
                             "(0, 0, 1); expected an up vector across it"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o")));
  r = run_process(base + " --eye 0,0,0 --rotation 1,0,0,0,1,0,0,0,-1");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--rotation: not a rotation (determinant -1"));
  r = run_process(sim + " scene truth " + dir.file("scene.yaml") + " --eye 0,0,0 --target 0,0,-1 -o " + dir.file("o"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("the camera --eye 0,0,0 --target 0,0,-1: up (0, 0, 1) is parallel"));
  std::ofstream(dir.file("bad.yaml")) << "name: bad\nimages:\n  - {name: k, file: frame.yaml}\n"
                                         "paths:\n  - name: typ\n    keyframes:\n"
                                         "      - {t: 0 s, eye: [0, 0, 0], target: [0, 0, 1]}\n"
                                         "      - {t: 1 s, eye: [0, 0, 0], target: [0, 0, 1], up: [0, -1, 0]}\n";
  r = run_process(sim + " render --no-truth --set scene.name=" + dir.file("bad.yaml") + " -o " + dir.file("o"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains(dir.file("bad.yaml") + ":7: paths[0].keyframes[0]: the default up (0, 0, 1) is parallel"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o")));
}

// `run --truth` judges each frame of a path by its own photograph: a folder (sorted by name) or a
// pattern with {frame}; stats.csv gets PSNR and SSIM over all pixels and over the covered ones, and
// the covered fraction, summary.json their means and what the truth was.
TEST_CASE("rgbd cli: run --truth judges every frame of a path by its photograph", "[scenes][rgbd][cli]") {
  TempDir dir;
  write_opencv_frame(dir);
  std::filesystem::create_directories(dir.file("photos"));
  for (const char* name : {"a.png", "b.png", "c.png"})
    std::filesystem::copy_file(dir.file("color.png"), dir.file("photos/") + name);
  std::filesystem::copy_file(dir.file("color.png"), dir.file("photos/0001.png"));
  const std::string run =
      sim + " run --set sim.frames=2 --set sim.trace=false --set scene.name=" + dir.file("scene.yaml") +
      fmt::format(" --set output.resolution={}x{} --set output.intrinsics='", kW, kH) + kCalibration + "'";
  const auto column = [](const std::string& csv, const std::string& name, int row) {
    std::istringstream in(csv);
    std::string header, line;
    std::getline(in, header);
    for (int r = 0; r <= row; ++r) std::getline(in, line);
    std::istringstream h(header), l(line);
    std::string key, value;
    while (std::getline(h, key, ',')) {
      std::getline(l, value, ',');
      if (key == name) return value;
    }
    return std::string("(no column)");
  };
  auto r = run_process(run + " --truth " + dir.file("photos") + " -o " + dir.file("run"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string csv = slurp(dir.file("run/stats.csv"));
  for (int row = 0; row < 2; ++row) {
    INFO(csv);
    CHECK(std::stod(column(csv, "psnr_dB", row)) >= 45);
    CHECK(std::stod(column(csv, "psnr_covered_dB", row)) >= 45);
    CHECK(std::stod(column(csv, "ssim_covered", row)) > 0.99);
    CHECK(std::stod(column(csv, "covered_fraction", row)) == 1);
  }
  const std::string summary = slurp(dir.file("run/summary.json"));
  CHECK_THAT(summary, Contains("\"truth\": \"" + dir.file("photos") + "\""));
  CHECK_THAT(summary, Contains("\"mean_psnr_covered_dB\": "));
  CHECK_THAT(summary, Contains("\"mean_covered_fraction\": 1"));
  // A pattern: frame 1 is photos/0001.png, frame 0 photos/0000.png, which is not there.
  r = run_process(run + " --truth " + dir.file("photos/{frame:04}.png") + " -o " + dir.file("run2"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--truth " + dir.file("photos/{frame:04}.png") + ": " + dir.file("photos/0000.png") +
                             ": no such image (frame 0)"));
  CHECK_FALSE(std::filesystem::exists(dir.file("run2")));
  std::filesystem::copy_file(dir.file("color.png"), dir.file("photos/0000.png"));
  r = run_process(run + " --truth " + dir.file("photos/{frame:04}.png") + " -o " + dir.file("run2"));
  REQUIRE(r.exit_code == 0);
  CHECK(std::stod(column(slurp(dir.file("run2/stats.csv")), "psnr_dB", 1)) >= 45);
  // Too few images in a folder, a single image for two frames, no truth at all: refused up front.
  std::filesystem::create_directories(dir.file("one"));
  std::filesystem::copy_file(dir.file("color.png"), dir.file("one/x.png"));
  r = run_process(run + " --truth " + dir.file("one") + " -o " + dir.file("run3"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("--truth " + dir.file("one") +
                             ": 1 images (.png, .jpg, .exr); expected one a frame, frames 0 to 1"));
  r = run_process(run + " --truth " + dir.file("color.png") + " -o " + dir.file("run3"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("one image for 2 frames; expected a pattern with {frame} or a folder"));
  r = run_process(run + " -o " + dir.file("run3"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("no geometry, so no ground truth") && Contains("expected --no-truth or --truth"));
  CHECK_FALSE(std::filesystem::exists(dir.file("run3")));
  r = run_process(run + " --no-truth -o " + dir.file("run3"));
  REQUIRE(r.exit_code == 0);
  CHECK(column(slurp(dir.file("run3/stats.csv")), "psnr_dB", 0).empty());
  CHECK(std::stod(column(slurp(dir.file("run3/stats.csv")), "hole_fraction", 0)) == 0);
}

namespace {
// A TUM RGB-D sequence made from the reading room: 9 frames of its walk (0.3 m at 1.2 m/s), each
// ray cast at 128 x 96 (fx = fy = 100, OpenCV's principal point at the centre), colour as 8-bit
// sRGB PNG and depth x 5000 as 16-bit PNG (0 past 13 m), the depth stamped 5 ms after its colour,
// the poses (camera to world, as quaternions) in groundtruth.txt; the scene file takes every 4th
// frame as a reference image.
constexpr int kSeqW = 128, kSeqH = 96, kSeqFrames = 9;
void write_sequence(const TempDir& dir) {
  const scenes::Scene room = scenes::Scene::open("room");
  const auto walk = room.path_cameras("typ", 30, kSeqFrames);
  std::filesystem::create_directories(dir.file("seq/rgb"));
  std::filesystem::create_directories(dir.file("seq/depth"));
  std::ofstream rgb(dir.file("seq/rgb.txt")), depth(dir.file("seq/depth.txt")), truth(dir.file("seq/groundtruth.txt"));
  rgb << "# color images\n# timestamp filename\n";
  depth << "# depth maps\n# timestamp filename\n";
  truth << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n";
  for (int k = 0; k < kSeqFrames; ++k) {
    const ibrw::Camera& c = walk[std::size_t(k)];
    const ibrw::Camera cam(kSeqW, kSeqH, {100, 100, 64, 48}, c.rotation(), c.center());
    const ibrw::DepthImage img = room.ground_truth(cam, 2);
    const double t = 1305031102.175304 + k / 30.0;
    const std::string name = fmt::format("{:.6f}.png", t), dname = fmt::format("{:.6f}.png", t + 0.005);
    scenes::write_png(dir.file("seq/rgb/" + name), img.color);
    std::vector<std::uint16_t> d(img.depth.size());
    for (std::size_t p = 0; p < d.size(); ++p)
      d[p] = std::isfinite(img.depth[p]) && img.depth[p] * 5000 < 65535
                 ? std::uint16_t(std::lround(img.depth[p] * 5000))
                 : 0;
    write_png16(dir.file("seq/depth/" + dname), kSeqW, kSeqH, d);
    rgb << fmt::format("{:.6f} rgb/{}\n", t, name);
    depth << fmt::format("{:.6f} depth/{}\n", t + 0.005, dname);
    const glm::dquat q = glm::quat_cast(glm::transpose(c.rotation()));
    truth << fmt::format("{:.6f} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", t, c.center().x,
                         c.center().y, c.center().z, q.x, q.y, q.z, q.w);
  }
  std::ofstream(dir.file("scene.yaml"))
      << "name: room_walk\nsequence: {tum: seq, every: 4, intrinsics: [100, 100, 63.5, 47.5]}\n";
}
}  // namespace

// The sequence as a scene, end to end: frames 0, 4 and 8 are the reference images; the path `typ`
// is the six held-out frames, each judged by its own photograph (no --truth needed).
TEST_CASE("rgbd cli: a TUM RGB-D sequence warps its held-out frames from every 4th", "[scenes][rgbd][cli][tum]") {
  TempDir dir;
  write_sequence(dir);
  const std::string run = sim + " run --set sim.trace=false --set scene.name=" + dir.file("scene.yaml") +
                          fmt::format(" --set output.resolution={}x{}", kSeqW, kSeqH) +
                          " --set output.intrinsics='100 100 63.5 47.5'";
  auto r = run_process(sim + " scene info " + dir.file("scene.yaml"));
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  r = run_process(run + " -o " + dir.file("run"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string csv = slurp(dir.file("run/stats.csv"));
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::istringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  const auto at = [&](const std::string& n) {
    return std::size_t(std::find(names.begin(), names.end(), n) - names.begin());
  };
  int rows = 0;
  double worst_covered = 1e9, worst_all = 1e9, least_fraction = 1;
  while (std::getline(in, line)) {
    std::vector<std::string> v;
    for (std::istringstream l(line); std::getline(l, header, ',');) v.push_back(header);
    worst_all = std::min(worst_all, std::stod(v.at(at("psnr_dB"))));
    worst_covered = std::min(worst_covered, std::stod(v.at(at("psnr_covered_dB"))));
    least_fraction = std::min(least_fraction, std::stod(v.at(at("covered_fraction"))));
    ++rows;
  }
  INFO(csv);
  CHECK(rows == kSeqFrames - 3);
  // Measured: see the commit; the thresholds leave a margin below it.
  CHECK(worst_covered >= 28);
  CHECK(worst_all >= 25);
  CHECK(least_fraction >= 0.95);
  CHECK_THAT(slurp(dir.file("run/summary.json")), Contains("\"truth\": \"the photographs of path 'typ'\""));

  // Bad input: one line naming the file and line, exit 2, no run folder.
  std::ofstream(dir.file("seq/groundtruth.txt"), std::ios::app) << "1305031103.9 1 2 3 0 0 0\n";
  r = run_process(run + " -o " + dir.file("bad"));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains(dir.file("seq/groundtruth.txt") +
                             ":12: '1305031103.9 1 2 3 0 0 0'; expected 'timestamp tx ty tz qx qy qz qw' a line"));
  CHECK_FALSE(std::filesystem::exists(dir.file("bad")));
}
