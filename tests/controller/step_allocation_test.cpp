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
