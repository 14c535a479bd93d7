// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <set>

#include "hk/controller/parameter_table.hpp"

using hk::controller::ControllerParams;
using hk::controller::ParameterOutcome;
using hk::controller::ParameterPhase;

TEST_CASE("DefaultParamsAreTheTablesDefaults", "[params]") {
  const ControllerParams p;
  for (const auto& spec : hk::controller::parameter_table()) {
    INFO(spec.name);
    CHECK(spec.get(p) == spec.default_value);
    CHECK(spec.min_value <= spec.default_value);
    CHECK(spec.default_value <= spec.max_value);
    CHECK(!spec.description.empty());
  }
  CHECK(p.eps_c == 0.1);
  CHECK(p.eps_a == 0.1);
  CHECK(p.learn_controller);
  CHECK(p.learn_model);
}

TEST_CASE("ParameterNamesAreUniqueAndHaveFlags", "[params]") {
  std::set<std::string> names;
  for (const auto& spec : hk::controller::parameter_table()) names.insert(std::string(spec.name));
  CHECK(names.size() == hk::controller::kParameterCount);
  CHECK(hk::controller::flag_name(*hk::controller::find_parameter("eps_c")) == "--eps-c");
  CHECK(hk::controller::flag_name(*hk::controller::find_parameter("learn_model")) ==
        "--learn-model");
}

TEST_CASE("SettingAParameterValidatesIt", "[params]") {
  ControllerParams p;
  const auto runtime = ParameterPhase::kRuntime;

  CHECK(set_parameter(p, "eps_c", 0.05, runtime).applied());
  CHECK(p.eps_c == 0.05);

  auto r = set_parameter(p, "eps_x", 1.0, runtime);
  CHECK(r.outcome == ParameterOutcome::kUnknownName);
  CHECK_THAT(r.reason.str(), Catch::Contains("eps_x"));

  r = set_parameter(p, "eps_c", std::numeric_limits<double>::quiet_NaN(), runtime);
  CHECK(r.outcome == ParameterOutcome::kNotANumber);
  r = set_parameter(p, "noise", std::numeric_limits<double>::infinity(), runtime);
  CHECK(r.outcome == ParameterOutcome::kNotANumber);

  r = set_parameter(p, "eps_c", -0.1, runtime);
  CHECK(r.outcome == ParameterOutcome::kOutOfRange);
  CHECK_THAT(r.reason.str(), Catch::Contains("[0, 10]"));

  CHECK(set_parameter(p, "learn_model", 0.5, runtime).outcome == ParameterOutcome::kOutOfRange);
  CHECK(set_parameter(p, "learn_model", 0.0, runtime).applied());
  CHECK_FALSE(p.learn_model);

  CHECK(set_parameter(p, "seed", 3.5, ParameterPhase::kStartUp).outcome ==
        ParameterOutcome::kOutOfRange);
  CHECK(set_parameter(p, "seed", 42.0, ParameterPhase::kStartUp).applied());
  CHECK(p.seed == 42u);
  CHECK(set_parameter(p, "seed", 43.0, runtime).outcome == ParameterOutcome::kNotAtRuntime);
  CHECK(set_parameter(p, "c_init", 0.5, runtime).outcome == ParameterOutcome::kNotAtRuntime);

  // A rejected value leaves the parameter as it was.
  CHECK(p.eps_c == 0.05);
  CHECK(p.seed == 42u);
}
