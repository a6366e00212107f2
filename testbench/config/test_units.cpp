// Quantities with units, as users write them in configs.
#include <catch2/catch.hpp>

#include "model/config/units.hpp"

using namespace we::config;

static double parse(const char* text, Dimension d) {
  std::string why;
  const auto v = parse_quantity(text, d, why);
  INFO(text << ": " << why);
  REQUIRE(v.has_value());
  return *v;
}

TEST_CASE("units: the paper's quantities parse to base units", "[config][units]") {
  CHECK(parse("300 MHz", Dimension::frequency) == Approx(300e6));
  CHECK(parse("533 MB/s", Dimension::bandwidth) == Approx(533e6));
  CHECK(parse("8 Gb/s", Dimension::bandwidth) == Approx(1e9));  // bits, not bytes
  CHECK(parse("64Gb/s", Dimension::bandwidth) == Approx(8e9));
  CHECK(parse("10 ns", Dimension::time) == Approx(10e-9));
  CHECK(parse("256 Mbit", Dimension::size) == Approx(32.0 * 1024 * 1024));
  CHECK(parse("2 KiB", Dimension::size) == Approx(2048));
  CHECK(parse("70 deg", Dimension::angle) == Approx(70));
  CHECK(parse("42", Dimension::bandwidth) == Approx(42));  // the base unit here; config keys refuse it
}

TEST_CASE("units: the datasheets' spellings, and which prefixes are binary", "[config][units]") {
  CHECK(parse("16 Gbps", Dimension::bandwidth) == Approx(2e9));   // gigabits
  CHECK(parse("16 GBps", Dimension::bandwidth) == Approx(16e9));  // gigabytes
  CHECK(parse("100 Mbps", Dimension::bandwidth) == Approx(12.5e6));
  CHECK(parse("533 MBps", Dimension::bandwidth) == Approx(533e6));
  CHECK(parse("1 MiB/s", Dimension::bandwidth) == Approx(1048576));
  CHECK(parse("1 KB", Dimension::size) == Approx(1000));
  CHECK(parse("1 MiB", Dimension::size) == Approx(1048576));
  CHECK(parse("1 GiB", Dimension::size) == Approx(1073741824.0));
  CHECK(parse("256 Mibit", Dimension::size) == Approx(parse("256 Mbit", Dimension::size)));
  CHECK(parse("8 Kibit", Dimension::size) == Approx(1024));
  CHECK_THAT(unit_names(Dimension::bandwidth),
             Catch::Contains("Gb/s") && Catch::Contains("Gbps, kBps, MBps, GBps accepted"));
  const std::string sizes = prefix_names(Dimension::size);
  CHECK_THAT(sizes, Catch::Contains("decimal (powers of 1000): kB, MB, GB"));
  CHECK_THAT(sizes, Catch::Contains("binary (powers of 1024): KiB, MiB, GiB, Kbit, Mbit, Gbit"));
  CHECK(prefix_names(Dimension::angle).empty());
}

TEST_CASE("units: bad quantities are refused with the reason", "[config][units]") {
  std::string why;
  CHECK_FALSE(parse_quantity("8 furlongs", Dimension::bandwidth, why));
  CHECK_THAT(why, Catch::Contains("furlongs") && Catch::Contains("Gb/s"));
  CHECK_FALSE(parse_quantity("fast", Dimension::frequency, why));
  CHECK_THAT(why, Catch::Contains("not a number"));
  CHECK_FALSE(parse_quantity("3 MHz", Dimension::none, why));
  CHECK_THAT(why, Catch::Contains("plain number"));
  CHECK_FALSE(parse_quantity("", Dimension::time, why));
  CHECK_FALSE(parse_quantity("nan Hz", Dimension::frequency, why));
}

TEST_CASE("units: formatting writes the value back in the chosen unit", "[config][units]") {
  CHECK(format_quantity(1e9, Dimension::bandwidth, "Gb/s") == "8 Gb/s");
  CHECK(format_quantity(300e6, Dimension::frequency, "MHz") == "300 MHz");
  CHECK(format_quantity(32.0 * 1024 * 1024, Dimension::size, "Mbit") == "256 Mbit");
  CHECK(is_unit(Dimension::time, "us"));
  CHECK_FALSE(is_unit(Dimension::time, "MHz"));
}
