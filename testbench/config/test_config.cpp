// Configs as users meet them: defaults, files, --set, and every kind of bad value refused clearly.
#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "model/config/config.hpp"
#include "model/config/derived.hpp"

using namespace we::config;

namespace {

// The message a config text is refused with ("" if accepted).
std::string error_of(const std::string& yaml) {
  try {
    Config c;
    c.merge_yaml(yaml, "bad.yaml");
    c.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string error_of_set(const std::string& assignment) {
  try {
    Config c;
    c.set(assignment);
    c.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("config: the defaults are the paper's and are valid", "[config]") {
  Config c;
  REQUIRE_NOTHROW(c.validate());
  CHECK(c.integer("nodes") == 4);
  CHECK(c.real("warp_array.clock") == Approx(300e6));
  CHECK(c.real("agp.bandwidth") == Approx(533e6));
  CHECK(c.real("ring.bandwidth") == Approx(1e9));
  CHECK(c.real("tile_cache.capacity") / 2048 == Approx(16384));  // 16 Ktiles
  CHECK(c.resolution("output.resolution").width == 720);
  CHECK(c.resolution("output.resolution").height == 486);
  CHECK(c.choice("host.mode") == "vfc");
  CHECK(c.source("nodes") == "default");
}

TEST_CASE("config: configs/warpengine.yaml holds exactly the table's defaults", "[config]") {
  const Config file = Config::load("configs/warpengine.yaml");
  const Config defaults;
  for (const auto& p : param_table()) {
    INFO(p.key);
    CHECK(file.value_text(p.key) == defaults.value_text(p.key));
    CHECK(file.source(p.key).rfind("configs/warpengine.yaml:", 0) == 0);  // every key is written out
  }
}

TEST_CASE("config: a file and --set override, in that order, and remember where from", "[config]") {
  Config c;
  c.merge_yaml("nodes: 9\nring:\n  bandwidth: 64 Gb/s\n", "mine.yaml");
  CHECK(c.integer("nodes") == 9);
  CHECK(c.source("ring.bandwidth") == "mine.yaml:3");
  c.set("nodes=16");
  c.set("host.mode=vfcts");
  c.set("output.resolution=1920x1080");
  CHECK(c.integer("nodes") == 16);
  CHECK(c.source("nodes") == "--set");
  CHECK(c.choice("host.mode") == "vfcts");
  CHECK(c.resolution("output.resolution").width == 1920);
  CHECK(c.real("ring.bandwidth") == Approx(8e9));
}

TEST_CASE("config: the resolved dump reads back to the same values", "[config]") {
  Config c;
  c.set("nodes=32");
  c.set("ring.bandwidth=16 Gb/s");
  c.set("output.resolution=HDTV");
  c.set("tile_cache.chips=4");
  Config back;
  back.merge_yaml(c.to_yaml(), "dump.yaml");
  for (const auto& p : param_table()) {
    INFO(p.key);
    CHECK(back.value_text(p.key) == c.value_text(p.key));
  }
}

TEST_CASE("config: an unknown key names file, line and a suggestion", "[config][errors]") {
  const auto e = error_of("nodes: 4\nring:\n  bandwith: 8 Gb/s\n");
  CHECK_THAT(e, Catch::StartsWith("bad.yaml:3: ring.bandwith: unknown key"));
  CHECK_THAT(e, Catch::Contains("did you mean ring.bandwidth?"));
  CHECK_THAT(error_of("node: 4\n"), Catch::Contains("did you mean nodes"));
  CHECK_THAT(error_of_set("ring.bandwith=8 Gb/s"),
             Catch::StartsWith("--set ring.bandwith=8 Gb/s: ring.bandwith: unknown key"));
  CHECK_THAT(error_of("warp_array:\n  clok: 300 MHz\n"), Catch::Contains("did you mean warp_array.clock"));
}

TEST_CASE("config: wrong types, bad units and impossible values are one-line errors", "[config][errors]") {
  struct Case {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"nodes: four\n", "bad.yaml:1: nodes: 'four' is not a number"},
      {"nodes: 2.5\n", "bad.yaml:1: nodes: '2.5' is not a whole number"},
      {"nodes: 0\n", "bad.yaml:1: nodes: 0 is out of range; expected 1 to 1024"},
      {"ring:\n  bandwidth: 8 furlongs\n", "bad.yaml:2: ring.bandwidth: 'furlongs' is not a bandwidth unit"},
      {"ring:\n  bandwidth: -1 Gb/s\n", "bad.yaml:2: ring.bandwidth: -1 Gb/s is out of range"},
      {"warp_array:\n  clock: 300 MB/s\n", "'MB/s' is not a frequency unit"},
      {"host:\n  mode: fast\n", "bad.yaml:2: host.mode: 'fast' is not one of the choices; expected vfc, vfcts or oc"},
      {"output:\n  resolution: big\n", "output.resolution: 'big' is not a resolution"},
      {"region:\n  width: 100\n", "bad.yaml:2: region.width: 100 is not a multiple of tile.size (16)"},
      {"tile_cache:\n  capacity: 1 KiB\n", "bad.yaml:2: tile_cache.capacity: 1024 B holds less than one tile (2048 B)"},
      {"tile_cache:\n  chips: 3\n", "tile_cache.chips: 3 chips; expected 1, 2 or 4"},
      {"sim:\n  quantum: 40 ms\n", "bad.yaml:2: sim.quantum: 40 ms is not shorter than a frame (33.33333333 ms"},
      {"ring: 8 Gb/s\n", "bad.yaml:1: ring: is a section; expected a map of its keys"},
      {"nodes:\n  count: 4\n", "bad.yaml:1: nodes: expected a integer value, not a map"},
      {"nodes: [4\n", "bad.yaml:"},
      {"- 4\n", "expected a map of keys at the top level"},
  };
  for (const auto& c : cases) {
    const auto e = error_of(c.yaml);
    INFO(c.yaml);
    CHECK_THAT(e, Catch::Contains(c.expect));
    CHECK(e.find('\n') == std::string::npos);
  }
  CHECK_THAT(error_of_set("nodes"), Catch::Contains("expected key=value"));
  CHECK_THAT(error_of_set("region.height=72"), Catch::StartsWith("--set: region.height: 72 is not a multiple"));
}

TEST_CASE("config: a value of a key with a dimension must carry a unit", "[config][errors][units]") {
  // A bare number was the base unit: 16 for ring.bandwidth ran the ring at 16 B/s.
  CHECK(error_of_set("ring.bandwidth=16") ==
        "--set ring.bandwidth=16: ring.bandwidth: 16 has no unit; expected a bandwidth such as 16 Gb/s (units: b/s, "
        "kb/s, Mb/s, Gb/s, B/s, kB/s, MB/s, GB/s, KiB/s, MiB/s, GiB/s; Kb/s, KB/s, bps, kbps, Mbps, Gbps, kBps, MBps, "
        "GBps accepted)");
  CHECK_THAT(error_of("agp:\n  latency: 5\n"),
             Catch::StartsWith("bad.yaml:2: agp.latency: 5 has no unit; expected a time such as 5 us (units: s, ms"));
  CHECK_THAT(error_of("warp_array:\n  clock: 3e8\n"),
             Catch::StartsWith("bad.yaml:2: warp_array.clock: 3e8 has no unit"));
  CHECK_THAT(error_of("output:\n  fov: 0\n"),
             Catch::Contains("output.fov: 0 has no unit; expected an angle such as 0 deg"));
  for (const auto& p : param_table()) {
    if (p.dim == Dimension::none) continue;
    INFO(p.key);
    CHECK_THAT(error_of_set(std::string(p.key) + "=1"), Catch::Contains(std::string(p.key) + ": 1 has no unit"));
  }
  // The datasheets' spellings, and dimensionless keys stay bare.
  Config c;
  c.set("ring.bandwidth=16 Gbps");
  c.set("agp.bandwidth=1 GBps");
  c.set("tile_cache.capacity=32 MiB");
  c.set("tile_cache.instruction_share=0.25");
  c.set("warp_array.subsamples=12");
  CHECK(c.real("ring.bandwidth") == Approx(2e9));
  CHECK(c.real("agp.bandwidth") == Approx(1e9));
  CHECK(c.real("tile_cache.capacity") == Approx(256.0 * 131072));  // 32 MiB = 256 Mbit
  CHECK(c.real("tile_cache.instruction_share") == Approx(0.25));
  CHECK(error_of("nodes: 8\ntile_cache:\n  instruction_share: 0.3\n").empty());
}

TEST_CASE("config: a missing file is an error naming it", "[config][errors]") {
  CHECK_THROWS_WITH(Config::load("no/such/config.yaml"), Catch::Contains("no/such/config.yaml: cannot open"));
}

TEST_CASE("config: every key is documented and docs/configuration.md's table is the generated one", "[config][docs]") {
  for (const auto& p : param_table()) {
    INFO(p.key);
    CHECK_FALSE(p.description.empty());
    CHECK(find_param(p.key) == &p);  // declared once
  }
  const std::string docs = read_file("docs/configuration.md");
  CHECK_THAT(docs, Catch::Contains(markdown_table()));
}

TEST_CASE("config: a tile's bytes are the paper's 2 KB, or 17 x 17 samples with a one-sample apron", "[config]") {
  Config c;
  CHECK(we::config::tile_bytes(c) == 16 * 16 * 8);
  CHECK(we::config::tile_cache_tiles(c) == 16384);  // 16 Ktiles a 256 Mbit chip (paper 3.2)
  c.set("tile.apron=1");
  CHECK(we::config::tile_bytes(c) == 17 * 17 * 8);
  CHECK(we::config::tile_cache_tiles(c) == 256 * 1024 * 1024 / 8 / (17 * 17 * 8));
}

TEST_CASE("config: scene.options.KEY holds the scene's own options, from a file or --set, and reads back",
          "[config][scene]") {
  Config c;
  CHECK(c.scene_options().empty());
  c.merge_yaml("scene:\n  name: bunny.ply\n  options:\n    y_up: 1\n    images: 12\n", "a.yaml");
  c.set("scene.options.elevation=-10");
  c.set("scene.options.images=6");  // --set after the file wins
  const std::map<std::string, double> want{{"elevation", -10}, {"images", 6}, {"y_up", 1}};
  CHECK(c.scene_options() == want);
  Config back;
  back.merge_yaml(c.to_yaml(), "dump.yaml");
  CHECK(back.scene_options() == want);
  CHECK(back.text("scene.name") == "bunny.ply");
  Config dotted;
  dotted.merge_yaml("scene.options.inside: 1\n", "b.yaml");
  CHECK(dotted.scene_options().at("inside") == 1);
}

TEST_CASE("config: a scene option that is not a number, or not a name, is refused", "[config][errors][scene]") {
  CHECK(
      error_of_set("scene.options.y_up=yes") ==
      "--set scene.options.y_up=yes: scene.options.y_up: 'yes' is not a number; expected a number (the scene's option: "
      "scenes/README.md)");
  CHECK_THAT(error_of_set("scene.options.y-up=1"),
             Catch::StartsWith("--set scene.options.y-up=1: scene.options.y-up: not an option name"));
  CHECK_THAT(error_of("scene:\n  options:\n    y_up: [1]\n"),
             Catch::StartsWith("bad.yaml:3: scene.options.y_up: expected a number, not a list"));
  CHECK_THAT(error_of("scene:\n  options:\n    y_up: 1\n    y_up: 0\n"), Catch::Contains("given a second time"));
  CHECK_THAT(error_of("scene:\n  options: 3\n"),
             Catch::Contains("scene.options: is a section; expected a map of its keys"));
  CHECK_THAT(error_of_set("scene.options.images=nan"), Catch::Contains("'nan' is not a number"));
}
