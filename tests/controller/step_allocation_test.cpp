// SPDX-License-Identifier: Apache-2.0
// After construction the controller step allocates nothing (STYLE.md 2), counted by
// common/counting_allocator.cpp.
#include <catch2/catch.hpp>

#include <stdlib.h>

#include <cmath>
#include <vector>

#include "common/counting_allocator.hpp"
#include "controller/test_matrices.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/checkpoint_writer.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"

using hk::test::heap_allocations;

TEST_CASE("TheCountersSeeAllocations", "[allocation]") {
  // Construction preallocates some twenty Eigen buffers: the counters must see them.
  long before = heap_allocations();
  hk::controller::HomeokineticController controller(3, 2);
  CHECK(heap_allocations() - before >= 15);
  CHECK(controller.motors() == 2);
  before = heap_allocations();
  std::vector<int> v(3);
  CHECK(heap_allocations() - before == 1);
  CHECK(v.size() == 3);
}

TEST_CASE("StepDoesNotAllocate", "[allocation]") {
  struct Shape {
    int n;
    int m;
  };
  const Shape shape = GENERATE(Shape{2, 2}, Shape{6, 3}, Shape{20, 20}, Shape{100, 100});
  INFO("n = " << shape.n << ", m = " << shape.m);
  hk::controller::HomeokineticController controller(shape.n, shape.m,
                                                    hk::test::safeguarded_params());
  std::mt19937_64 rng(4);
  std::vector<Eigen::VectorXd> inputs;
  for (int t = 0; t < 20; ++t) inputs.push_back(hk::test::uniform_vector(shape.n, 1.0, rng));
  Eigen::VectorXd y(shape.m);
  const Eigen::VectorXd bad = Eigen::VectorXd::Constant(shape.n, std::nan(""));

  const long before = heap_allocations();
  for (const auto& x : inputs) controller.step(x, y);
  controller.step(bad, y);
  const long during = heap_allocations() - before;

  CHECK(during == 0);
  CHECK(controller.state().step == 20);
  CHECK(controller.last_report().learned_controller);  // the counted steps did learn
}

TEST_CASE("CheckpointSnapshotsDoNotAllocateInTheLoop", "[allocation][checkpoint]") {
  char pattern[] = "/tmp/hk-ckw-XXXXXX";
  REQUIRE(::mkdtemp(pattern) != nullptr);
  const std::string path = std::string(pattern) + "/controller.json";
  hk::controller::HomeokineticController controller(6, 3, hk::test::safeguarded_params());
  Eigen::VectorXd y(3);
  std::mt19937_64 rng(1);
  {
    hk::controller::CheckpointWriter writer(path);
    REQUIRE(writer.submit(controller));  // the first one makes the snapshot
    writer.write_now(controller);
    long during = 0;
    int submitted = 0;
    for (int t = 0; t < 200; ++t) {
      const Eigen::VectorXd x = hk::test::uniform_vector(6, 1.0, rng);
      controller.step(x, y);
      const long before = heap_allocations();
      submitted += writer.submit(controller) ? 1 : 0;
      during += heap_allocations() - before;
    }
    CHECK(during == 0);
    CHECK(submitted > 0);
    writer.write_now(controller);
  }
  const auto restored = hk::controller::load_checkpoint(path);
  CHECK(restored.state().C == controller.state().C);
  CHECK(restored.state().step == 200);
}

// Issue 13: the parameter service runs on the real-time thread. Once warmed up (slots reserved
// for the controller's shape, the status list reserved), no request allocates: sets, C and h,
// scheduled and due requests, refusals, get, list and a full queue.
TEST_CASE("ParameterRequestsDoNotAllocateOnceWarmedUp", "[allocation][parameter_requests]") {
  using hk::controller::ParameterAction;
  using hk::controller::ParameterRequest;
  using hk::controller::ParameterRequests;
  hk::controller::HomeokineticController controller(6, 3);
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.1);
  Eigen::VectorXd y(3);
  controller.step(x, y);
  ParameterRequests requests;
  requests.reserve_values(6 * 3);
  std::vector<hk::controller::RequestStatus> out;
  out.reserve(ParameterRequests::kMaxStatusesPerCall);
  auto make = [](ParameterAction action, const char* name, double value, std::size_t values,
                 std::int64_t at) {
    ParameterRequest r;
    r.action = action;
    r.name = name;
    r.value = value;
    r.values.assign(values, 0.25);
    r.apply_at_step = at;
    return r;
  };
  const std::vector<ParameterRequest> inputs = {
      make(ParameterAction::kSet, "eps_c", 0.05, 0, -1),
      make(ParameterAction::kSet, "eps_a", -1.0, 0, -1),      // out of range
      make(ParameterAction::kSet, "no_such_name", 1, 0, -1),  // unknown
      make(ParameterAction::kSet, "C", 0, 18, -1),
      make(ParameterAction::kSet, "C", 0, 5, -1),       // wrong shape
      make(ParameterAction::kSet, "h", 0, 3, 5),        // scheduled
      make(ParameterAction::kSet, "C", 0, 18, 6),       // scheduled
      make(ParameterAction::kSet, "eps_c", 0.1, 0, 0),  // its step has passed
      make(ParameterAction::kSet, "seed", 2, 0, -1),    // not at runtime
      make(ParameterAction::kGet, "noise", 0, 0, -1),
      make(ParameterAction::kList, "", 0, 0, -1),
      make(ParameterAction::kReinitialize, "reinitialize", 2, 0, -1),
  };
  std::vector<ParameterRequest> flood(ParameterRequests::kMaxPending + 4,
                                      make(ParameterAction::kSet, "noise", 0.1, 0, 1'000'000));

  const long before = heap_allocations();
  for (const auto& r : inputs) {
    out.clear();
    requests.handle(&controller, r, out);
  }
  for (int t = 0; t < 8; ++t) {
    out.clear();
    requests.apply_due(controller, out);
    controller.step(x, y);
  }
  for (const auto& r : flood) {
    out.clear();
    requests.handle(&controller, r, out);
  }
  const long during = heap_allocations() - before;

  CHECK(during == 0);
  CHECK(controller.params().eps_c == 0.05);
  CHECK(controller.state().C(2, 5) == 0.25);
  CHECK(controller.state().h(2) == 0.25);
  CHECK(requests.pending() == ParameterRequests::kMaxPending);
  CHECK(out.back().result == hk::controller::ParameterOutcome::kQueueFull);
}
