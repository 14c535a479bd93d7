// SPDX-License-Identifier: Apache-2.0
#include "hk/node/parameter_wire.hpp"

#include <catch2/catch.hpp>

using hk::controller::ParameterOutcome;

TEST_CASE("EveryParameterOutcomeHasItsWireResult", "[wire]") {
  using hk::node::wire_result;
  CHECK(wire_result(ParameterOutcome::kApplied) == hk::PARAM_APPLIED);
  CHECK(wire_result(ParameterOutcome::kScheduled) == hk::PARAM_SCHEDULED);
  CHECK(wire_result(ParameterOutcome::kUnknownName) == hk::PARAM_REJECTED_UNKNOWN_NAME);
  CHECK(wire_result(ParameterOutcome::kOutOfRange) == hk::PARAM_REJECTED_OUT_OF_RANGE);
  CHECK(wire_result(ParameterOutcome::kNotANumber) == hk::PARAM_REJECTED_NOT_A_NUMBER);
  CHECK(wire_result(ParameterOutcome::kWrongShape) == hk::PARAM_REJECTED_WRONG_SHAPE);
  CHECK(wire_result(ParameterOutcome::kNotAtRuntime) == hk::PARAM_REJECTED_NOT_AT_RUNTIME);
  CHECK(wire_result(ParameterOutcome::kStepPassed) == hk::PARAM_REJECTED_STEP_PASSED);
  CHECK(wire_result(ParameterOutcome::kQueueFull) == hk::PARAM_REJECTED_QUEUE_FULL);
}

TEST_CASE("AParameterUpdateBecomesTheRequestItSays", "[wire]") {
  hk::ParameterUpdate u;
  u.robot("r");
  u.action(hk::PARAM_SET);
  u.request_id(42);
  u.name("C");
  u.values({1, 2, 3, 4});
  u.apply_at_step(500);
  auto r = hk::node::request_from_wire(u);
  CHECK(r.action == hk::controller::ParameterAction::kSet);
  CHECK(r.id == 42);
  CHECK(r.name == "C");
  CHECK(r.values == std::vector<double>{1, 2, 3, 4});
  CHECK(r.apply_at_step == 500);
  u.action(hk::PARAM_LIST);
  CHECK(hk::node::request_from_wire(u).action == hk::controller::ParameterAction::kList);
  u.action(hk::PARAM_GET);
  CHECK(hk::node::request_from_wire(u).action == hk::controller::ParameterAction::kGet);
}
