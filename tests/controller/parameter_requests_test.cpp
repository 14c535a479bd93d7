// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <limits>

#include "hk/controller/parameter_requests.hpp"

using hk::controller::HomeokineticController;
using hk::controller::ParameterOutcome;
using hk::controller::ParameterRequest;
using hk::controller::ParameterRequests;

namespace {

ParameterRequest request(const std::string& name, double value, std::int64_t at = -1) {
  ParameterRequest r;
  r.id = 7;
  r.name = name;
  r.value = value;
  r.apply_at_step = at;
  return r;
}

void steps(HomeokineticController& c, int count) {
  Eigen::VectorXd y(c.motors());
  for (int i = 0; i < count; ++i) c.step(Eigen::VectorXd::Constant(c.sensors(), 0.1 * i), y);
}

}  // namespace

TEST_CASE("RequestsApplyAtOnceOrAreRejectedWithTheReason", "[parameter_requests]") {
  HomeokineticController c(2, 2);
  steps(c, 1);
  ParameterRequests requests;
  auto s = requests.submit(c, request("eps_c", 0.05));
  CHECK(s.result == ParameterOutcome::kApplied);
  CHECK(s.id == 7);
  CHECK(c.params().eps_c == 0.05);
  CHECK(s.value == 0.05);
  CHECK(s.max_value == 10.0);
  CHECK(requests.submit(c, request("eps_x", 1)).result == ParameterOutcome::kUnknownName);
  CHECK(requests.submit(c, request("eps_a", -1)).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.submit(c, request("noise", std::numeric_limits<double>::quiet_NaN())).result ==
        ParameterOutcome::kNotANumber);
  CHECK(requests.submit(c, request("seed", 3)).result == ParameterOutcome::kNotAtRuntime);
  const auto rejected = requests.submit(c, request("eps_a", -1));
  CHECK_THAT(rejected.reason.str(), Catch::Contains("outside [0, 10]"));
  CHECK(c.params().eps_a == 0.1);  // unchanged
}

TEST_CASE("ControllerMatrixAndBiasAreSetWithTheirShapes", "[parameter_requests]") {
  HomeokineticController c(3, 2);
  ParameterRequests requests;
  ParameterRequest r = request("C", 0);
  r.values = {0.6, 0.6, 0.6, 0.6, 0.6, 0.7};
  CHECK(requests.submit(c, r).result == ParameterOutcome::kApplied);
  CHECK(c.state().C(1, 2) == 0.7);
  CHECK(c.state().C(0, 1) == 0.6);
  r.values = {0.6, 0.6};
  const auto wrong = requests.submit(c, r);
  CHECK(wrong.result == ParameterOutcome::kWrongShape);
  CHECK_THAT(wrong.reason.str(), Catch::Contains("needs 6 values (2 x 3, row-major), got 2"));
  ParameterRequest h = request("h", 0);
  h.values = {0.3, -0.3};
  CHECK(requests.submit(c, h).result == ParameterOutcome::kApplied);
  CHECK(c.state().h(1) == -0.3);
  h.values = {0.3, std::numeric_limits<double>::infinity()};
  CHECK(requests.submit(c, h).result == ParameterOutcome::kNotANumber);
  CHECK(c.state().h(1) == -0.3);
}

TEST_CASE("ScheduledRequestsApplyExactlyAtTheirStep", "[parameter_requests]") {
  HomeokineticController c(2, 2);
  ParameterRequests requests;
  steps(c, 3);
  CHECK(requests.submit(c, request("learn_controller", 0, 10)).result ==
        ParameterOutcome::kScheduled);
  CHECK(requests.submit(c, request("eps_c", 0.2, 2)).result == ParameterOutcome::kStepPassed);
  CHECK(requests.submit(c, request("nonsense", 1, 20)).result == ParameterOutcome::kUnknownName);
  CHECK(requests.pending() == 1);
  std::vector<hk::controller::RequestStatus> applied;
  for (int t = 3; t < 12; ++t) {
    requests.apply_due(c, applied);
    if (t < 10) {
      REQUIRE(c.params().learn_controller);
      REQUIRE(applied.empty());
    }
    steps(c, 1);
  }
  REQUIRE(applied.size() == 1);
  CHECK(applied[0].result == ParameterOutcome::kApplied);
  CHECK(applied[0].step == 10);
  CHECK_FALSE(c.params().learn_controller);
  CHECK(requests.pending() == 0);
}

TEST_CASE("ForgettingThePreviousStepSkipsOneLearningStep", "[controller]") {
  HomeokineticController c(2, 2);
  steps(c, 2);
  const Eigen::MatrixXd C = c.state().C;
  c.forget_previous_step();
  steps(c, 1);
  CHECK(c.state().C == C);
  CHECK_FALSE(c.last_report().learned_model);
  steps(c, 1);
  CHECK(c.state().C != C);
}

// Issue 12, finding 3: 2000 scheduled requests grew the controller by 260 MB. One bounded queue.
TEST_CASE("ScheduledAndHeldRequestsShareOneBoundedQueue", "[parameter_requests][hostile]") {
  ParameterRequests requests;
  for (std::size_t k = 0; k < ParameterRequests::kMaxPending; ++k) {
    REQUIRE(requests.hold(request("eps_c", 0.2)).result == ParameterOutcome::kScheduled);
  }
  const auto full = requests.hold(request("eps_c", 0.2));
  CHECK(full.result == ParameterOutcome::kQueueFull);
  CHECK_THAT(full.reason.str(), Catch::Contains("64 requests wait already"));
  HomeokineticController c(2, 2);
  std::vector<hk::controller::RequestStatus> released;
  requests.release_held(c, released);
  CHECK(released.size() == ParameterRequests::kMaxPending);
  CHECK(requests.pending() == 0);
  for (int k = 0; k < 2000; ++k) {
    const auto s = requests.submit(c, request("eps_a", 0.05, 1'000'000 + k));
    REQUIRE(s.result == (static_cast<std::size_t>(k) < ParameterRequests::kMaxPending
                             ? ParameterOutcome::kScheduled
                             : ParameterOutcome::kQueueFull));
  }
  CHECK(requests.pending() == ParameterRequests::kMaxPending);
}

TEST_CASE("AScheduledRequestIsCheckedWhenItArrives", "[parameter_requests][hostile]") {
  HomeokineticController c(2, 3);
  ParameterRequests requests;
  steps(c, 2);
  CHECK(requests.submit(c, request("eps_c", 99, 50)).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.submit(c, request("eps_c", std::nan(""), 50)).result ==
        ParameterOutcome::kNotANumber);
  // A start-up parameter for a later step: refused now, not "scheduled".
  CHECK(requests.submit(c, request("seed", 3, 50)).result == ParameterOutcome::kNotAtRuntime);
  ParameterRequest C = request("C", 0, 50);
  C.values = {1, 2};
  CHECK(requests.submit(c, C).result == ParameterOutcome::kWrongShape);
  C.values = {0, 0, 0, 0, 0, 1e308};
  CHECK(requests.submit(c, C).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.pending() == 0);
  // Held requests: what can be known without n and m.
  CHECK(requests.hold(request("nonsense", 1)).result == ParameterOutcome::kUnknownName);
  CHECK(requests.hold(request("noise", -1)).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.hold(request("seed", 3)).result ==
        ParameterOutcome::kScheduled);  // step 0: allowed
  CHECK(requests.hold(request("seed", 3, 10)).result == ParameterOutcome::kNotAtRuntime);
  ParameterRequest h = request("h", 0);
  h.values = {1e308};
  CHECK(requests.hold(h).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.pending() == 1);
}

TEST_CASE("CAndHAreBoundedLikeTheTable", "[parameter_requests][hostile]") {
  HomeokineticController c(1, 2);
  ParameterRequests requests;
  ParameterRequest h = request("h", 0);
  h.values = {100, -100};
  CHECK(requests.submit(c, h).result == ParameterOutcome::kApplied);
  h.values = {100.5, 0};
  const auto s = requests.submit(c, h);
  CHECK(s.result == ParameterOutcome::kOutOfRange);
  CHECK(s.max_value == 100);
  CHECK(c.state().h(0) == 100);
}

TEST_CASE("AnEarlyRequestIsHeldAndAppliedAtTheFirstFrame", "[parameter_requests]") {
  ParameterRequests requests;
  std::vector<hk::controller::RequestStatus> out;
  requests.handle(nullptr, request("eps_c", 0.07), out);  // no sensor frame yet
  REQUIRE(out.size() == 1);
  CHECK(out[0].result == ParameterOutcome::kScheduled);
  CHECK(requests.pending() == 1);
  HomeokineticController c(2, 2);  // the first frame starts the controller
  out.clear();
  requests.release_held(c, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].result == ParameterOutcome::kApplied);
  CHECK(c.params().eps_c == 0.07);
  CHECK(requests.pending() == 0);
}

TEST_CASE("ListAndGetAnswerFromTheTable", "[parameter_requests]") {
  HomeokineticController c(2, 2);
  ParameterRequests requests;
  std::vector<hk::controller::RequestStatus> out;
  ParameterRequest list;
  list.action = hk::controller::ParameterAction::kList;
  list.id = 3;
  requests.handle(&c, list, out);
  CHECK(out.size() == hk::controller::kParameterCount);
  for (const auto& s : out) CHECK(s.id == 3);

  out.clear();
  ParameterRequest get = request("eps_a", 0.0);
  get.action = hk::controller::ParameterAction::kGet;
  requests.handle(&c, get, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].name == "eps_a");
  CHECK(out[0].value == c.params().eps_a);

  out.clear();
  get.name = "no_such";
  requests.handle(&c, get, out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].result == ParameterOutcome::kUnknownName);

  out.clear();
  requests.handle(nullptr, list, out);  // before the first frame there is nothing to list
  REQUIRE(out.size() == 1);
  CHECK(out[0].result == ParameterOutcome::kNotAtRuntime);
  CHECK(requests.pending() == 0);  // queries never take room in the queue
}

// Issue 13 review: a request far ahead would hold its slot for good; a re-initialisation is at
// once and drops what was pending for the old controller.
TEST_CASE("ARequestTooFarAheadIsRefusedAndReinitialisingEmptiesTheQueue",
          "[parameter_requests][hostile]") {
  HomeokineticController c(2, 2);
  ParameterRequests requests;
  const auto far = requests.submit(c, request("eps_c", 0.2, ParameterRequests::kMaxStepsAhead + 1));
  CHECK(far.result == ParameterOutcome::kOutOfRange);
  CHECK_THAT(far.reason.str(), Catch::Contains("steps ahead"));
  CHECK(requests.hold(request("eps_c", 0.2, INT64_MAX)).result == ParameterOutcome::kOutOfRange);
  CHECK(requests.submit(c, request("eps_c", 0.2, 100)).result == ParameterOutcome::kScheduled);
  std::vector<hk::controller::RequestStatus> out;
  ParameterRequest reinit = request("reinitialize", 1, 50);
  reinit.action = hk::controller::ParameterAction::kReinitialize;
  CHECK_FALSE(requests.handle(&c, reinit, out));  // not at a step
  CHECK(out.back().result == ParameterOutcome::kOutOfRange);
  CHECK(requests.pending() == 1);
  reinit.apply_at_step = -1;
  CHECK(requests.handle(&c, reinit, out));
  CHECK(out.back().result == ParameterOutcome::kApplied);
  CHECK(requests.pending() == 0);
}
