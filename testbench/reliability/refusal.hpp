// What a bad-input case asserts of `warpengine-sim run`, shared by test_bad_input.cpp,
// test_data_checks.cpp and test_input_checks.cpp: exit code 2, one line on stderr naming the bad
// file (and line and key) and what is wrong, and nothing left behind.
#pragma once

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "common/process.hpp"

namespace we::test {

// The executable, stopped after 60 s: a case that would block (reading a FIFO) fails, never hangs.
inline const std::string timed_sim = "timeout 60 " WE_SIM_EXE;
inline const std::filesystem::path corpus = WE_CORPUS_DIR;
// Small, so a good case (and a bad one that is found late) costs little.
inline const std::string small =
    " --set scene.scale=0.1 --set output.resolution=64x48 --set nodes=2"
    " --set sim.frames=2 --set sim.trace=false";

// Runs `args` with `-o <dir>/run` and checks the refusal: exit 2, one line naming `file` and
// containing `what`, and nothing in `dir` but the inputs the case made there. Returns the run.
inline ProcessResult expect_refused(const TempDir& dir, const std::string& args, const std::string& file,
                                    const std::string& what) {
  namespace fs = std::filesystem;
  std::vector<fs::path> before;
  for (const auto& e : fs::directory_iterator(dir.path)) before.push_back(e.path());
  const auto r = run_process(timed_sim + " run" + args + " -o " + (dir.path / "run").string());
  INFO(args.substr(0, 1000) << "\nstderr: " << r.err.substr(0, 1000));
  CHECK(r.exit_code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::StartsWith("warpengine-sim: error: "));
  CHECK_THAT(r.err, Catch::Contains(file));
  CHECK_THAT(r.err, Catch::Contains(what));
  CHECK(r.out.empty());
  std::vector<fs::path> after;
  for (const auto& e : fs::directory_iterator(dir.path)) after.push_back(e.path());
  CHECK(after.size() == before.size());  // no run folder, no run.partial-*
  return r;
}

inline std::string in_corpus(const std::string& relative) { return (corpus / relative).string(); }

// Corpus files, each with the text its refusal must contain.
struct Case {
  const char* file;
  const char* what;
};

// Each case refused when given as `option` (the file's path follows it), in a folder of its own.
inline void expect_each_refused(const std::vector<Case>& cases, const std::string& option) {
  for (const auto& c : cases) {
    TempDir dir;
    expect_refused(dir, option + in_corpus(c.file), in_corpus(c.file), c.what);
  }
}

}  // namespace we::test
