// sim.fidelity auto: the cheapest fidelity within the bound, chosen on calibration frames and
// recorded in the manifest; analytic when nothing contends, at when a link saturates.
#include <catch2/catch.hpp>

#include "common/process.hpp"
#include "testbench/cli/fidelity_auto.hpp"

using namespace we::test;  // the helpers of common/process.hpp

namespace {
const std::string small = we::test::small_box + " --set sim.trace=false --set sim.fidelity=auto --no-truth";
}  // namespace

TEST_CASE("fidelity auto: the cheapest fidelity within the bound, else the last", "[cli][fidelity]") {
  using we::cli::cheapest_within;
  const std::vector<std::pair<std::string, double>> e{{"analytic", 5.0}, {"lt", 1.5}, {"at", 0.0}};
  CHECK(cheapest_within(e, 2.0) == 1);
  CHECK(cheapest_within(e, 5.0) == 0);
  CHECK(cheapest_within(e, 1.0) == 2);
  CHECK(cheapest_within({{"analytic", 3.0}, {"lt", 3.0}}, 2.0) == 1);
}

TEST_CASE("fidelity auto: analytic when uncontended, recorded in the manifest", "[cli][fidelity]") {
  TempDir d;
  const auto r = run_process(sim + " run" + small + " -o " + (d.path / "run").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string m = slurp(d.path / "run" / "manifest.json");
  CHECK_THAT(m, Catch::Contains("\"fidelity_auto_choice\": \"analytic\"") &&
                    Catch::Contains("\"fidelity_auto_bound_pct\": 2.0") &&
                    Catch::Contains("\"fidelity_auto_calibration_frames\": 3"));
  CHECK_THAT(slurp(d.path / "run" / "summary.json"), Catch::Contains("\"fidelity\": \"analytic\""));
  CHECK_THAT(slurp(d.path / "run" / "config.yaml"), Catch::Contains("fidelity: auto"));
}

TEST_CASE("fidelity auto: at when the ring saturates, and its error is measured", "[cli][fidelity]") {
  TempDir d;
  const auto r =
      run_process(sim + " run" + small + " --set 'ring.bandwidth=0.01 Gb/s' -o " + (d.path / "run").string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::string m = slurp(d.path / "run" / "manifest.json");
  CHECK_THAT(
      m, Catch::Contains("\"fidelity_auto_choice\": \"at\"") && Catch::Contains("\"fidelity_auto_error_pct\": 0.0"));
  // The cheaper fidelities were measured off by more than the bound.
  const auto lt = m.find("\"lt\": ");
  REQUIRE(lt != std::string::npos);
  CHECK(std::stod(m.substr(lt + 6)) > 2.0);
  CHECK_THAT(slurp(d.path / "run" / "summary.json"), Catch::Contains("\"fidelity\": \"at\""));
}

TEST_CASE("fidelity auto: a loose bound accepts the cheapest", "[cli][fidelity]") {
  TempDir d;
  const auto r = run_process(sim + " run" + small + " --set 'ring.bandwidth=0.01 Gb/s' --set sim.auto_bound=100 -o " +
                             (d.path / "run").string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(slurp(d.path / "run" / "manifest.json"), Catch::Contains("\"fidelity_auto_choice\": \"analytic\""));
}
