// SPDX-License-Identifier: Apache-2.0
// A flag's number check refuses NaN and infinities, which CLI11's own checks let through.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "hk/common/finite_validators.hpp"

namespace {

// Parses `--x VALUE` against `check`: "" when taken, else CLI11's message.
std::string parse(const CLI::Validator& check, const std::string& value, double& x) {
  CLI::App app("test");
  app.add_option("--x", x)->check(check);
  std::vector<std::string> args = {value, "--x"};  // CLI11 takes them in reverse order
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("AFlagsNumberCheckRefusesNaNAndInfinities", "[command_line][hostile]") {
  double x = 0;
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999"}) {
    INFO(bad);
    CHECK(parse(hk::common::FiniteRange(0.0, 10.0), bad, x).find("not a finite number") !=
          std::string::npos);
    CHECK(parse(hk::common::FinitePositive(), bad, x).find("not a finite number") !=
          std::string::npos);
    CHECK(parse(hk::common::FiniteNonNegative(), bad, x).find("not a finite number") !=
          std::string::npos);
    // What they replace lets it through (every comparison with NaN is false), the infinities
    // aside for the range.
    if (std::string(bad).find("nan") != std::string::npos ||
        std::string(bad).find("NaN") != std::string::npos) {
      CHECK(parse(CLI::Range(0.0, 10.0), bad, x).empty());
    }
  }
  CHECK(parse(hk::common::FiniteRange(0.0, 10.0), "2.5", x).empty());
  CHECK(x == 2.5);
  CHECK_FALSE(parse(hk::common::FiniteRange(0.0, 10.0), "11", x).empty());
  CHECK_FALSE(parse(hk::common::FinitePositive(), "0", x).empty());
  CHECK(parse(hk::common::FiniteNonNegative(), "0", x).empty());
  CHECK_FALSE(parse(hk::common::FiniteRange(0.0, 10.0), "abc", x).empty());
  int k = 0;
  CLI::App app("test");
  app.add_option("--k", k)->check(hk::common::FiniteRange(1, 5));
  std::vector<std::string> args = {"3", "--k"};
  app.parse(args);
  CHECK(k == 3);
}
