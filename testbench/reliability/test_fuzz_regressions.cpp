// Every input the fuzzers found a fault with (corpus/fuzz/<target>/), and the bad-input corpus
// itself (text files and bad_files.hpp's EXRs, the data checks' among them), replayed through the fuzz targets
// in-process: each must now end in the reader's own error or a clean read. A regression shows as an escaping exception,
// or under the asan and fuzz presets as a sanitizer report.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "bad_files.hpp"
#include "common/process.hpp"
#include "testbench/fuzz/targets.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path corpus = WE_CORPUS_DIR;

void replay(const char* target, const fs::path& folder) {
  const auto run = we::fuzz::find(target);
  REQUIRE(run != nullptr);
  if (!fs::exists(folder)) return;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().filename() == "README.md") continue;
    const std::string bytes = we::test::slurp(e.path());
    INFO(target << " <- " << e.path().string());
    CHECK_NOTHROW(run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
  }
}
}  // namespace

TEST_CASE("fuzz regressions: what the fuzzers found, and the corpus, end in the readers' own errors",
          "[reliability][fuzz]") {
  CHECK(we::fuzz::find("nothing") == nullptr);
  for (const char* t : {"config", "scene_file", "exr", "mesh"}) replay(t, corpus / "fuzz" / t);
  replay("config", corpus / "configs");
  replay("scene_file", corpus / "scenes");
  replay("mesh", corpus / "meshes");
}

TEST_CASE("fuzz regressions: the bad EXRs of the bad-input test end in the EXR reader's own errors",
          "[reliability][fuzz]") {
  using we::test::write_exr_channels;
  constexpr auto H = Imf::HALF, F = Imf::FLOAT, U = Imf::UINT;
  const we::test::TempDir dir;
  int n = 0;
  const auto exr = [&] { return dir.path / ("bad" + std::to_string(n++) + ".exr"); };
  we::test::write_truncated_exr(exr(), 0.5);
  we::test::write_truncated_exr(exr(), 0.02);
  write_exr_channels(exr(), {{"R", H}, {"G", H}, {"B", H}});
  write_exr_channels(exr(), {{"R", H}, {"G", H}, {"B", H}, {"Z", H}});
  write_exr_channels(exr(), {{"R", H}, {"G", H}, {"B", H}, {"Z", U}});
  write_exr_channels(exr(), {{"R", U}, {"G", H}, {"B", H}, {"Z", F}});
  write_exr_channels(exr(), {{"R", H}, {"G", H}, {"B", H}, {"Z", F, 2}});
  we::test::write_exr_with_depth(exr(), std::numeric_limits<float>::quiet_NaN());  // read since: no sample
  we::test::write_exr_with_depth(exr(), -1.0f);
  we::test::write_exr_declaring_size(exr(), 60000, 60000, 64 * 1024);
  we::test::write_exr_declaring_size(exr(), 60000, 60000);
  we::test::write_exr_declaring_size(exr(), 1 << 30, 1 << 30);
  // The data checks' (test_data_checks.cpp): header depth ranges, colours, depths before the hither plane.
  using we::test::write_exr_with_ranges;
  write_exr_with_ranges(exr(), [](std::vector<float>& r) { r[0] = std::numeric_limits<float>::quiet_NaN(); });
  write_exr_with_ranges(exr(), [](std::vector<float>& r) { r[2] = -1; });
  write_exr_with_ranges(exr(), [](std::vector<float>& r) { r[4] = 3, r[5] = 1; });
  write_exr_with_ranges(exr(), [](std::vector<float>& r) { r.resize(6); });
  write_exr_with_ranges(exr(), [](std::vector<float>& r) { r[6] = 2.5, r[7] = 3; });
  we::test::write_edited_exr(exr(), [](we::ibrw::DepthImage& img) { img.color.at(3, 4).g = std::nanf(""); });
  we::test::write_edited_exr(exr(),
                             [](we::ibrw::DepthImage& img) { std::fill(img.depth.begin(), img.depth.end(), 1e-9f); });
  CHECK(n == 19);
  replay("exr", dir.path);
}
