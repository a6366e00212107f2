// Frame files written off the critical path are the files written in place, and a failed write is
// the writer's own one-line error.
#include <algorithm>
#include <catch2/catch.hpp>

#include "common/process.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/error.hpp"
#include "scenes/png_image.hpp"
#include "testbench/cli/frame_writer.hpp"

using we::cli::FrameWriter;
using namespace we::test;  // the helpers of common/process.hpp

namespace {

we::ibrw::Image gradient(int w, int h, float shift) {
  we::ibrw::Image img(w, h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) img.at(i, j) = {float(i) / float(w), float(j) / float(h), shift};
  return img;
}

const we::ibrw::Camera camera(40, 30, we::ibrw::Intrinsics{30, 30, 20, 15}, glm::dmat3(1.0), glm::dvec3(0.0));

}  // namespace

TEST_CASE("frame writer: every frame's PNG and EXR are the ones written in place, and no temporary is left",
          "[cli][frame_writer]") {
  TempDir dir;
  const int frames = 2 * static_cast<int>(FrameWriter::kQueued) + 1;  // more than wait at once
  {
    FrameWriter w;
    for (int f = 0; f < frames; ++f) {
      const std::string base = (dir.path / ("f" + std::to_string(f))).string();
      w.add(base + ".png", base + ".exr", camera, gradient(40, 30, 0.1f * float(f)));
    }
    w.finish();
  }
  for (int f = 0; f < frames; ++f) {
    const std::string base = (dir.path / ("f" + std::to_string(f))).string(), ref = (dir.path / "ref").string();
    we::scenes::write_png(ref + ".png", gradient(40, 30, 0.1f * float(f)));
    we::scenes::write_color_image(ref + ".exr", camera, gradient(40, 30, 0.1f * float(f)));
    INFO("frame " << f);
    CHECK(slurp(base + ".png") == slurp(ref + ".png"));
    CHECK(slurp(base + ".exr") == slurp(ref + ".exr"));
  }
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
  CHECK(files == 2 * static_cast<std::size_t>(frames) + 2);  // the frames and the reference pair
}

TEST_CASE("frame writer: a frame it cannot write is one line naming the file, from finish() and every later add()",
          "[cli][frame_writer][errors]") {
  TempDir dir;
  const std::string missing = (dir.path / "f").string();
  std::filesystem::create_directories(missing + ".png/taken");  // a folder where the PNG should go
  FrameWriter w;
  w.add(missing + ".png", missing + ".exr", camera, gradient(40, 30, 0));
  std::string message;
  try {
    w.finish();
  } catch (const we::scenes::SceneError& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Contains(missing + ".png"));
  CHECK(std::count(message.begin(), message.end(), '\n') == 0);
  CHECK_THROWS_AS(w.add((dir.path / "g.png").string(), (dir.path / "g.exr").string(), camera, gradient(40, 30, 0)),
                  we::scenes::SceneError);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path)) ++entries;
  CHECK(entries == 1);  // the folder only: neither the failed file's temporary nor anything after it
}
