// Every input the fuzzers found a fault with (corpus/fuzz/<target>/), and the bad-input corpus
// itself (text files and bad_files.hpp's EXRs), replayed through the fuzz targets in-process: each
// must now end in the reader's own error or a clean read. A regression shows as an escaping
// exception, or under the asan and fuzz presets as a sanitizer report.
#include <catch2/catch.hpp>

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

TEST_CASE("fuzz regressions: what the fuzzers found, and the corpus, end in the readers' own errors", "[reliability][fuzz]") {
  CHECK(we::fuzz::find("nothing") == nullptr);
  for (const char* t : {"config", "scene_file", "exr", "mesh"}) replay(t, corpus / "fuzz" / t);
  replay("config", corpus / "configs");
  replay("scene_file", corpus / "scenes");
  replay("mesh", corpus / "meshes");
}

TEST_CASE("fuzz regressions: the bad EXRs of the bad-input test end in the EXR reader's own errors", "[reliability][fuzz]") {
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
  we::test::write_exr_with_depth(exr(), std::numeric_limits<float>::quiet_NaN());
  we::test::write_exr_with_depth(exr(), -1.0f);
  we::test::write_exr_declaring_size(exr(), 60000, 60000, 64 * 1024);
  we::test::write_exr_declaring_size(exr(), 60000, 60000);
  we::test::write_exr_declaring_size(exr(), 1 << 30, 1 << 30);
  CHECK(n == 12);
  replay("exr", dir.path);
}
