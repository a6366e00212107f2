// Depth-image EXR I/O: exact round trips, the camera in the header, and every bad input.
#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfTestFile.h>
#include <stb/stb_image.h>

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/png_image.hpp"
#include "test_util.hpp"

using namespace we;
using Catch::Matchers::Contains;

namespace {

// A small image with a camera off the axes and a principal point off centre.
ibrw::DepthImage sample_image(int w = 24, int h = 16) {
  ibrw::DepthImage img;
  ibrw::Camera base = ibrw::Camera::look_at(w, h, 63, {3.2, -7.5, 2.1}, {0.4, 1.3, 0.8});
  ibrw::Intrinsics k = base.intrinsics();
  k.cx += 1.37;
  k.cy -= 0.61;
  k.fy *= 1.01;
  img.camera = ibrw::Camera(w, h, k, base.rotation(), base.center());
  img.color = ibrw::Image(w, h);
  img.depth.resize(static_cast<std::size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      img.color.at(i, j) = {0.013f * i, 0.7f - 0.02f * j, 0.3333f};
      img.depth[static_cast<std::size_t>(j) * w + i] =
          (i + j) % 7 == 0 ? std::numeric_limits<float>::infinity() : 1.0f + 0.1234567f * i + 0.01f * j;
    }
  scenes::round_to_half(img.color);
  return img;
}

struct BadFile {
  bool z = true, camera = true, subsample_r = false;
  float depth0 = 2;
};

// Writes an EXR by hand, with whatever is wrong with it.
void write_exr(const std::string& path, const BadFile& b, int w = 8, int h = 8) {
  Imf::Header header(w, h);
  header.channels().insert("R", b.subsample_r ? Imf::Channel(Imf::HALF, 2, 2) : Imf::Channel(Imf::HALF));
  header.channels().insert("G", Imf::Channel(Imf::HALF));
  header.channels().insert("B", Imf::Channel(Imf::HALF));
  if (b.z) header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
  if (b.camera) {
    Imf::addWorldToCamera(header, Imath::M44f());
    Imf::addWorldToNDC(header, Imath::M44f(0.5f, 0, 0, 0, 0, -0.5f, 0, 0, 0.5f, 0.5f, 0, 1, 0, 0, 1, 0));
  }
  std::vector<Imath::half> c(static_cast<std::size_t>(w) * h, Imath::half(0.5f));
  std::vector<float> z(static_cast<std::size_t>(w) * h, 2.0f);
  z[5] = b.depth0;
  Imf::FrameBuffer fb;
  const std::size_t hs = sizeof(Imath::half);
  fb.insert("R", b.subsample_r ? Imf::Slice(Imf::HALF, reinterpret_cast<char*>(c.data()), hs, hs * w, 2, 2)
                               : Imf::Slice(Imf::HALF, reinterpret_cast<char*>(c.data()), hs, hs * w));
  fb.insert("G", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(c.data()), hs, hs * w));
  fb.insert("B", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(c.data()), hs, hs * w));
  if (b.z) fb.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), sizeof(float), sizeof(float) * w));
  Imf::OutputFile out(path.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

}  // namespace

TEST_CASE("scenes: depth images read back bit for bit", "[scenes][exr]") {
  scenes::test::TempDir dir;
  const auto img = sample_image();
  const std::string path = dir.file("a.exr");
  scenes::write_depth_image(path, img);
  const auto back = scenes::read_depth_image(path);
  REQUIRE(back.width() == img.width());
  REQUIRE(back.height() == img.height());
  CHECK(std::memcmp(back.color.rgb.data(), img.color.rgb.data(), img.color.rgb.size() * sizeof(glm::vec3)) == 0);
  CHECK(std::memcmp(back.depth.data(), img.depth.data(), img.depth.size() * sizeof(float)) == 0);
  // No temporary left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  CHECK(files == 1);
}

TEST_CASE("scenes: a camera read from the header projects a point to the right pixel", "[scenes][exr]") {
  scenes::test::TempDir dir;
  const auto img = sample_image(640, 480);
  scenes::write_depth_image(dir.file("cam.exr"), img);
  const ibrw::Camera cam = scenes::read_depth_image_camera(dir.file("cam.exr"));
  for (const glm::dvec3 x : {glm::dvec3(0.4, 1.3, 0.8), glm::dvec3(-2.0, 4.0, 3.5), glm::dvec3(5.0, 9.0, -1.0)}) {
    const glm::dvec3 want = img.camera.project(x), got = cam.project(x);
    CHECK(std::abs(got.x - want.x) < 1e-3);
    CHECK(std::abs(got.y - want.y) < 1e-3);
    CHECK(std::abs(got.z - want.z) < 1e-9);
  }

  SECTION("the standard attributes follow OpenEXR's conventions") {
    Imf::InputFile in(dir.file("cam.exr").c_str());
    const Imath::M44f w2c = Imf::worldToCamera(in.header()), w2n = Imf::worldToNDC(in.header());
    const glm::dvec3 x(0.4, 1.3, 0.8);
    const glm::dvec3 uvz = img.camera.project(x);
    Imath::V3f ndc, c;
    w2n.multVecMatrix(Imath::V3f(0.4f, 1.3f, 0.8f), ndc);  // row vector times matrix, then the divide
    w2c.multVecMatrix(Imath::V3f(0.4f, 1.3f, 0.8f), c);
    CHECK(ndc.x == Approx(uvz.x / 640).margin(1e-5));  // NDC (0, 0) top left, (1, 1) bottom right
    CHECK(ndc.y == Approx(uvz.y / 480).margin(1e-5));
    const glm::dvec3 cc = img.camera.to_camera(x);
    CHECK(c.x == Approx(cc.x).margin(1e-4));   // right
    CHECK(c.y == Approx(-cc.y).margin(1e-4));  // OpenEXR camera y is up
    CHECK(c.z == Approx(cc.z).margin(1e-4));   // forward, positive in front
  }

  SECTION("a file with only the standard attributes still has its camera") {
    const Imath::M44f w2c = [&] {
      Imf::InputFile in(dir.file("cam.exr").c_str());
      return Imf::worldToCamera(in.header());
    }();
    const Imath::M44f w2n = [&] {
      Imf::InputFile in(dir.file("cam.exr").c_str());
      return Imf::worldToNDC(in.header());
    }();
    Imf::Header header(640, 480);
    for (const char* c : {"R", "G", "B", "Z"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::addWorldToCamera(header, w2c);
    Imf::addWorldToNDC(header, w2n);
    std::vector<float> z(640 * 480, 1.0f);
    Imf::FrameBuffer fb;
    for (const char* c : {"R", "G", "B", "Z"})
      fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(z.data()), 4, 4 * 640));
    {
      Imf::OutputFile out(dir.file("std.exr").c_str(), header);
      out.setFrameBuffer(fb);
      out.writePixels(480);
    }
    const ibrw::Camera std_cam = scenes::read_depth_image_camera(dir.file("std.exr"));
    const glm::dvec3 x(0.4, 1.3, 0.8);
    CHECK(std::abs(std_cam.project(x).x - img.camera.project(x).x) < 1e-2);  // float precision
    CHECK(std::abs(std_cam.project(x).y - img.camera.project(x).y) < 1e-2);
  }
}

TEST_CASE("scenes: bad depth images are one-line errors naming the file", "[scenes][exr]") {
  scenes::test::TempDir dir;
  const auto fails_with = [&](const std::string& name, const std::string& what) {
    const std::string path = dir.file(name);
    REQUIRE_THROWS_MATCHES(scenes::read_depth_image(path), scenes::SceneError,
                           Catch::Matchers::Predicate<scenes::SceneError>(
                               [&](const scenes::SceneError& e) {
                                 const std::string m = e.what();
                                 return m.rfind(path + ": ", 0) == 0 && m.find(what) != std::string::npos &&
                                        m.find('\n') == std::string::npos;
                               },
                               path + ": ... " + what));
  };
  SECTION("missing Z") {
    write_exr(dir.file("noz.exr"), {false});
    fails_with("noz.exr", "missing channel Z");
  }
  SECTION("no camera") {
    write_exr(dir.file("nocam.exr"), {true, false});
    fails_with("nocam.exr", "no camera");
  }
  SECTION("negative depth") {
    write_exr(dir.file("neg.exr"), {true, true, false, -1.5f});
    fails_with("neg.exr", "bad depth -1.5 at pixel (5, 0)");
  }
  SECTION("channels of different sizes") {
    write_exr(dir.file("sub.exr"), {true, true, true});
    fails_with("sub.exr", "channel R is subsampled 2x2");
  }
  SECTION("truncated") {
    scenes::write_depth_image(dir.file("full.exr"), sample_image(64, 64));
    const auto size = std::filesystem::file_size(dir.file("full.exr"));
    std::filesystem::copy_file(dir.file("full.exr"), dir.file("cut.exr"));
    std::filesystem::resize_file(dir.file("cut.exr"), size * 2 / 3);
    fails_with("cut.exr", "truncated");
    std::filesystem::resize_file(dir.file("cut.exr"), 100);  // inside the header
    fails_with("cut.exr", "truncated");
  }
  SECTION("not a file") { fails_with("absent.exr", "no such file"); }
  SECTION("not an EXR") {
    std::ofstream(dir.file("text.exr")) << "hello";
    fails_with("text.exr", "not a readable OpenEXR file");
  }
}

TEST_CASE("scenes: PNG previews are sRGB encoded", "[scenes][png]") {
  scenes::test::TempDir dir;
  ibrw::Image img(3, 1);
  img.at(0, 0) = {0, 0.5f, 1};
  img.at(1, 0) = {0.22f, 2.0f, -1.0f};  // out of range clamps
  img.at(2, 0) = {0.0031308f, 0.04f, 0.9f};
  scenes::write_png(dir.file("p.png"), img);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(dir.file("p.png").c_str(), &w, &h, &n, 3);
  REQUIRE(px);
  CHECK(w == 3);
  CHECK(h == 1);
  CHECK(int(px[0]) == 0);
  CHECK(int(px[1]) == 188);  // sRGB(0.5) = 0.7354
  CHECK(int(px[2]) == 255);
  CHECK(int(px[3]) == 129);  // sRGB(0.22) = 0.5064
  CHECK(int(px[4]) == 255);
  CHECK(int(px[5]) == 0);
  stbi_image_free(px);
  CHECK(scenes::srgb_decode(scenes::srgb_encode(0.3f)) == Approx(0.3f).epsilon(1e-5));
}

TEST_CASE("scenes: windows of a depth image read only what they need, equal to the whole", "[scenes][exr][tiles]") {
  scenes::test::TempDir dir;
  const auto img = sample_image(70, 45);  // partial tiles on the right and bottom
  scenes::write_depth_image(dir.file("t.exr"), img);
  CHECK(Imf::isTiledOpenExrFile(dir.file("t.exr").c_str()));
  write_exr(dir.file("scan.exr"), {});  // a scanline file, 8 x 8
  const auto scan_all = scenes::read_depth_image(dir.file("scan.exr"));
  const scenes::DepthImageReader tiled(dir.file("t.exr")), scan(dir.file("scan.exr"));
  const scenes::DepthImageReader memory(std::make_shared<const ibrw::DepthImage>(img));
  const auto same = [](const scenes::PixelWindow& w, const ibrw::DepthImage& all) {
    for (int j = 0; j < w.color.height; ++j)
      for (int i = 0; i < w.color.width; ++i)
        if (std::memcmp(&w.color.at(i, j), &all.color.at(w.x0 + i, w.y0 + j), sizeof(glm::vec3)) != 0 ||
            std::memcmp(&w.depth[static_cast<std::size_t>(j) * w.color.width + i],
                        &all.depth[static_cast<std::size_t>(w.y0 + j) * all.width() + w.x0 + i], 4) != 0)
          return false;
    return true;
  };
  for (const auto& [x, y, w, h] : std::vector<std::array<int, 4>>{
           {0, 0, 16, 16}, {16, 32, 16, 13}, {5, 7, 30, 20}, {64, 32, 6, 13}, {60, 40, 50, 50}, {0, 0, 70, 45}}) {
    const auto a = tiled.read(x, y, w, h), b = memory.read(x, y, w, h);
    INFO("window " << x << ", " << y << ", " << w << " x " << h);
    CHECK(a.color.width == std::min(w, 70 - x));
    CHECK(a.color.height == std::min(h, 45 - y));
    CHECK(same(a, img));
    CHECK(same(b, img));
  }
  CHECK(same(scan.read(2, 3, 4, 4), scan_all));
  // Each tile's depth range is in the header: selection needs no pixels.
  REQUIRE(tiled.range_tile() == 16);
  for (int ty = 0; ty < 3; ++ty)
    for (int tx = 0; tx < 5; ++tx) {
      float lo = std::numeric_limits<float>::infinity(), hi = 0;
      for (int j = ty * 16; j < std::min(45, ty * 16 + 16); ++j)
        for (int i = tx * 16; i < std::min(70, tx * 16 + 16); ++i)
          lo = std::min(lo, img.z(i, j)), hi = std::max(hi, img.z(i, j));
      CHECK(tiled.depth_range(tx, ty) == glm::vec2(lo, hi));
      CHECK(memory.depth_range(tx, ty) == glm::vec2(lo, hi));
    }
  // A file without them (a scanline file of another tool) has them from its pixels.
  REQUIRE(scan.range_tile() == 16);
  CHECK(scan.depth_range(0, 0) == glm::vec2(2, 2));
}

TEST_CASE("scenes: a bad depth is found in the window that holds it", "[scenes][exr][tiles]") {
  scenes::test::TempDir dir;
  auto img = sample_image(70, 45);
  img.color.rgb[5].g = std::nanf("");  // pixel (5, 0)
  scenes::write_depth_image(dir.file("nan.exr"), img);
  const scenes::DepthImageReader r(dir.file("nan.exr"));  // the header is fine
  CHECK(r.read(0, 2, 8, 6).depth.size() == 48);
  REQUIRE_THROWS_WITH(r.read(4, 0, 4, 4), Catch::Matchers::StartsWith(dir.file("nan.exr") + ": bad colour (") &&
                                              Catch::Matchers::EndsWith(") at pixel (5, 0); expected finite R, G, B"));
}

// NaN depth is a sample with no depth (an RGB-D frame's unmeasured pixel): it is written and read
// back as it is, outside every tile's range; a tile of nothing else has sky's range, (+inf, +inf).
TEST_CASE("scenes: depths that are not there (NaN) read back, in no tile's range", "[scenes][exr]") {
  scenes::test::TempDir dir;
  auto img = sample_image(40, 20);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) img.depth[std::size_t(j) * 40 + i] = std::nanf("");  // tile (0, 0)
  img.depth[std::size_t(3) * 40 + 20] = std::nanf("");                                // one pixel of tile (1, 0)
  scenes::write_depth_image(dir.file("holes.exr"), img);
  const auto back = scenes::read_depth_image(dir.file("holes.exr"));
  CHECK(std::memcmp(back.depth.data(), img.depth.data(), img.depth.size() * sizeof(float)) == 0);
  const scenes::DepthImageReader r(dir.file("holes.exr"));
  CHECK(std::isinf(r.depth_range(0, 0).x));
  CHECK(std::isinf(r.depth_range(0, 0).y));
  const auto whole = scenes::tile_depth_ranges(img, 16);
  CHECK(r.depth_range(1, 0) == glm::vec2(whole[2], whole[3]));
  CHECK(std::isfinite(whole[2]));
}

TEST_CASE("scenes: a rendered frame is written with its camera and no Z", "[scenes][exr]") {
  scenes::test::TempDir dir;
  const auto img = sample_image();
  const std::string path = dir.file("frame.exr");
  scenes::write_color_image(path, img.camera, img.color);
  Imf::InputFile in(path.c_str());
  CHECK(in.header().channels().findChannel("R") != nullptr);
  CHECK(in.header().channels().findChannel("Z") == nullptr);
  CHECK(Imf::hasWorldToCamera(in.header()));
  CHECK(Imf::hasWorldToNDC(in.header()));
  CHECK_THROWS_WITH(scenes::read_depth_image(path), Contains(path) && Contains("Z"));
}
