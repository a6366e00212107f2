// `warpengine-sim scene ...` as a user meets it: list, info, generate (with a scene folder that
// reads back), truth, a mesh's options on the command line, and one-line errors with exit code 2.
#include <algorithm>
#include <catch2/catch.hpp>

#include "common/process.hpp"
#include "scenes/depth_image_io.hpp"
#include "scenes/scene.hpp"
#include "test_meshes.hpp"
#include "test_util.hpp"

using Catch::Matchers::Contains;
using we::test::lines;
using we::test::run_process;
using we::test::sim;

TEST_CASE("scenes: scene list and info", "[scenes][cli]") {
  we::scenes::test::TempDir dir;
  auto r = run_process(sim + " scene list");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("town") && Contains("helicopter") && Contains("room") && Contains("sphere"));
  r = run_process(sim + " scene info town --scale 0.03 --option blocks=2");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("images 108 (18 cameras or panoramas)") && Contains("cells 4") && Contains("rot"));
}

TEST_CASE("scenes: scene generate makes a path's cells and writes a scene folder that reads back", "[scenes][cli]") {
  we::scenes::test::TempDir dir;
  const std::string out = dir.file("town");
  auto r = run_process(sim + " scene generate town --scale 0.03 --option blocks=2 --path rot --previews -o " + out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("48 images ready"));
  CHECK(std::filesystem::exists(out + "/images/p0_0_0.px.png"));
  const auto s = we::scenes::Scene::open(out + "/scene.yaml");
  REQUIRE(s.image_count() == 108);
  const auto gen = we::scenes::Scene::open("town", 0.03, {{"blocks", 2}});
  std::size_t files = 0;
  for (std::size_t i = 0; i < s.image_count(); ++i) {
    if (s.image_spec(i).file.empty()) continue;  // not on the path: left to the generator
    ++files;
    const auto a = s.image(i), b = gen.image(i);  // the folder's copy and the cache's
    CHECK(a->depth == b->depth);
    CHECK(a->color.rgb == b->color.rgb);
  }
  CHECK(files == 48);
  r = run_process(sim + " scene info " + out);  // the folder stands for its scene.yaml
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("108 (18 cameras or panoramas)") &&
                        Contains("48 ready"));  // the folder's files; the rest are made when first used
}

TEST_CASE("scenes: scene truth writes EXR and PNG of a path's frame or of a camera", "[scenes][cli]") {
  we::scenes::test::TempDir dir;
  auto r = run_process(sim + " scene truth sphere --frame 3 -o " + dir.file("t"));
  REQUIRE(r.exit_code == 0);
  const auto img = we::scenes::read_depth_image(dir.file("t/truth.exr"));
  CHECK(img.width() == 720);
  CHECK(std::filesystem::exists(dir.file("t/truth.png")));
  r = run_process(sim + " scene truth step --eye 0,0,0 --target 0,1,0 -o " + dir.file("e"));
  REQUIRE(r.exit_code == 0);
  CHECK(we::scenes::read_depth_image(dir.file("e/truth.exr")).z(100, 243) == Approx(3));
}

TEST_CASE("scenes: scene errors are one line and exit code 2", "[scenes][cli]") {
  we::scenes::test::TempDir dir;
  for (const std::string& args : std::vector<std::string>{
           "info castle", "info town --option blocks", "truth sphere --frame 999 -o " + dir.file("x"),
           "truth sphere --path nowhere -o " + dir.file("x"), "info sphere --option sides=3"}) {
    const auto r = run_process(sim + " scene " + args);
    CHECK(r.exit_code == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Contains("warpengine-sim: error: "));
  }
  CHECK_FALSE(std::filesystem::exists(dir.file("x")));
}

TEST_CASE("scenes: a mesh's options are --option of render (scene.options.KEY), refused in one line when wrong",
          "[scenes][cli][mesh]") {
  we::scenes::test::TempDir dir;
  we::scenes::test::write_textured_gltf(dir.path().string(), true);
  const std::string base = sim + " render --set scene.name=" + dir.file("square.glb") +
                           " --set output.resolution=64x48 --set scene.scale=0.25 -o " + dir.file("out");
  auto r = run_process(base + " --option images=4 --option top=0");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("4 reference images") && Contains("PSNR"));
  CHECK_THAT(we::test::slurp(dir.path() / "out" / "config.yaml"),
             Contains("  options:\n    images: 4") && Contains("top: 0"));
  r = run_process(base + " --option sides=3");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains(dir.file("square.glb") + ": option sides=3: unknown or out of range; expected images"));
  r = run_process(base + " --set scene.options.y_up=yes");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("scene.options.y_up: 'yes' is not a number"));
  r = run_process(sim + " config explain scene.options.y_up");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("an option of the scene") && Contains("--option y_up=NUMBER"));
}

TEST_CASE("scenes: an MTL's Kd left out beside map_Kd is said once on stderr; mtl_kd=1 multiplies, silently",
          "[scenes][cli][texture]") {
  we::scenes::test::TempDir dir;
  we::scenes::test::write_textured_obj(dir.path().string());  // Kd 0.8 with map_Kd, as Blender writes it
  auto r = run_process(sim + " scene info " + dir.file("square.obj"));
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("warpengine-sim: warning: " + dir.file("square.obj") +
                             ": material 'painted': Kd 0.8 0.8 0.8 left out beside its map_Kd texture") &&
                        Contains("mtl_kd=1"));
  r = run_process(sim + " scene info " + dir.file("square.obj") + " --option mtl_kd=1");
  CHECK(r.exit_code == 0);
  CHECK(r.err.empty());
  r = run_process(sim + " scene info " + dir.file("square.obj") + " --option mtl_kd=2");
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Contains("mtl_kd (0 or 1)"));
}
