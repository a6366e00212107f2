// Every input the fuzzers found a fault with (corpus/fuzz/<target>/), and the bad-input corpus
// itself, replayed through the fuzz targets in-process: each must now end in the reader's own
// error or a clean read. A regression shows as an escaping exception, or under the asan preset as
// a sanitizer report.
#include <catch2/catch.hpp>

#include <filesystem>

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
