// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "controller/test_matrices.hpp"
#include "hk/common/atomic_file.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/checkpoint_writer.hpp"

using hk::controller::ControllerParams;
using hk::controller::HomeokineticController;

namespace {

std::string temp_path(const char* name) {
  char pattern[] = "/tmp/hk-checkpoint-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  return std::string(dir) + "/" + name;
}

HomeokineticController trained_controller() {
  ControllerParams p;
  p.noise = 0.05;
  p.reg = 1e-3;
  p.init_random = 0.1;
  p.seed = 17;
  HomeokineticController controller(4, 3, p);
  std::mt19937_64 rng(1);
  Eigen::VectorXd y(3);
  for (int t = 0; t < 50; ++t) controller.step(hk::test::uniform_vector(4, 1.0, rng), y);
  REQUIRE(controller.set_parameter("eps_c", 0.07).applied());
  return controller;
}

}  // namespace

TEST_CASE("CheckpointRoundTripResumesTheExactSequence", "[checkpoint]") {
  HomeokineticController original = trained_controller();
  const std::string path = temp_path("controller.json");
  hk::controller::save_checkpoint(path, original);
  HomeokineticController resumed = hk::controller::load_checkpoint(path);

  CHECK(resumed.sensors() == 4);
  CHECK(resumed.motors() == 3);
  CHECK(resumed.state().step == original.state().step);
  CHECK(resumed.state().C == original.state().C);
  CHECK(resumed.state().A == original.state().A);
  CHECK(resumed.state().h == original.state().h);
  CHECK(resumed.state().b == original.state().b);
  CHECK(resumed.params().eps_c == 0.07);
  CHECK(resumed.params().seed == 17u);

  // Learning and noise continue bit for bit as if there had been no restart.
  std::mt19937_64 rng(2);
  Eigen::VectorXd y1(3), y2(3);
  for (int t = 0; t < 100; ++t) {
    const Eigen::VectorXd x = hk::test::uniform_vector(4, 1.0, rng);
    original.step(x, y1);
    resumed.step(x, y2);
    REQUIRE(y1 == y2);
  }
  CHECK(resumed.state().C == original.state().C);
  ::unlink(path.c_str());
}

TEST_CASE("StateOutHoldsExactlyTheLearntMatrices", "[checkpoint]") {
  const HomeokineticController c = trained_controller();
  const nlohmann::json j = hk::controller::learnt_matrices_json(c.state());
  CHECK(j.size() == 4);
  REQUIRE(j.at("C").size() == 3);
  REQUIRE(j.at("C")[0].size() == 4);
  CHECK(j.at("C")[2][1].get<double>() == c.state().C(2, 1));
  CHECK(j.at("A").size() == 4);
  CHECK(j.at("A")[0].size() == 3);
  CHECK(j.at("A")[3][2].get<double>() == c.state().A(3, 2));
  CHECK(j.at("h").size() == 3);
  CHECK(j.at("b").size() == 4);
}

TEST_CASE("BadCheckpointsAreRefusedWithTheReason", "[checkpoint]") {
  const nlohmann::json good = hk::controller::checkpoint_json(trained_controller());
  auto refused = [](const nlohmann::json& j) {
    try {
      hk::controller::controller_from_checkpoint(j);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(refused(good) == "accepted");

  nlohmann::json j = good;
  j["format"] = "something-else";
  CHECK_THAT(refused(j), Catch::Contains("not a controller checkpoint"));
  j = good;
  j["version"] = 99;
  CHECK_THAT(refused(j), Catch::Contains("version 99"));
  j = good;
  j["C"][0].erase(0);
  CHECK_THAT(refused(j), Catch::Contains("'C' must be 3 x 4"));
  j = good;
  j["A"][1][1] = "x";
  CHECK_THAT(refused(j), Catch::Contains("A[1][1] is not a number"));
  j = good;
  j["params"]["eps_c"] = -1.0;
  CHECK_THAT(refused(j), Catch::Contains("'eps_c'"));
  j = good;
  j["params"]["no_such"] = 1.0;
  CHECK_THAT(refused(j), Catch::Contains("unknown parameter 'no_such'"));
  j = good;
  j.erase("b");
  CHECK_THAT(refused(j), Catch::Contains("no field 'b'"));
  j = good;
  j["random_state"] = "garbage";
  CHECK_THAT(refused(j), Catch::Contains("random_state"));
  // Found by checkpoint_fuzz: a "format" that is not text threw nlohmann's type_error, which is
  // not a std::runtime_error (corpus/checkpoint/crash-format-array).
  for (const nlohmann::json& format : {nlohmann::json::array({1}), nlohmann::json(7),
                                       nlohmann::json::object(), nlohmann::json(nullptr)}) {
    j = good;
    j["format"] = format;
    CHECK_THAT(refused(j), Catch::Contains("not a controller checkpoint"));
  }
}

TEST_CASE("CorruptCheckpointFileNamesThePath", "[checkpoint]") {
  const std::string path = temp_path("torn.json");
  hk::common::write_file_atomically(path, "{\"format\": \"hk-controller-checkpoint\", \"C\": [");
  CHECK_THROWS_WITH(hk::controller::load_checkpoint(path),
                    Catch::Contains(path) && Catch::Contains("not valid JSON"));
  ::unlink(path.c_str());
  CHECK_THROWS_WITH(hk::controller::load_checkpoint(path), Catch::Contains(path));
}

// Issue 12: deeply nested JSON crashed the loader; n = 129 was accepted; no size limit.
TEST_CASE("HostileCheckpointFilesAreRefusedNotFollowed", "[checkpoint][hostile]") {
  const std::string path = temp_path("hostile.json");
  const std::string deep = std::string(1'000'000, '[') + std::string(1'000'000, ']');
  hk::common::write_file_atomically(path, deep);
  CHECK_THROWS_WITH(hk::controller::load_checkpoint(path),
                    Catch::Contains(path) && Catch::Contains("nested deeper than 4"));
  CHECK_THROWS_WITH(hk::controller::parse_checkpoint_text("{\"a\": [[[[1]]]]}"),
                    Catch::Contains("nested deeper"));

  hk::common::write_file_atomically(path,
                                    std::string(hk::controller::kMaxCheckpointBytes + 1, ' '));
  CHECK_THROWS_WITH(hk::controller::load_checkpoint(path), Catch::Contains("larger than"));

  // The largest controller the wire allows round-trips; one sensor more is refused.
  HomeokineticController big(128, 128);
  hk::controller::save_checkpoint(path, big);
  CHECK(hk::controller::load_checkpoint(path).sensors() == 128);
  nlohmann::json j = hk::controller::checkpoint_json(HomeokineticController(2, 2));
  j["sensors"] = 129;
  CHECK_THROWS_WITH(hk::controller::controller_from_checkpoint(j),
                    Catch::Contains("'sensors' must be a whole number from 1 to 128"));
  ::unlink(path.c_str());
}

TEST_CASE("A checkpoint that cannot be written is counted, and the writer goes on",
          "[checkpoint]") {
  const auto controller = trained_controller();
  hk::controller::CheckpointWriter writer("/nonexistent-hk-dir/controller.json");
  writer.write_now(controller);
  CHECK(writer.failures() == 1);
  writer.write_now(controller);
  CHECK(writer.failures() == 2);
}

TEST_CASE("OneCheckpointThreadWritesEachRobotsFileAndCountsEachRobotsFailures", "[checkpoint]") {
  // A fleet's robots share the thread: each file is a slot, written with its own controller, and
  // one robot's unwritable file is that robot's failure alone.
  const auto first = trained_controller();
  HomeokineticController second = trained_controller();
  std::mt19937_64 rng(5);
  Eigen::VectorXd y(3);
  for (int t = 0; t < 20; ++t) second.step(hk::test::uniform_vector(4, 1.0, rng), y);
  hk::controller::CheckpointWriter writer;
  const std::string a = temp_path("fleet-a.json"), b = temp_path("fleet-b.json");
  const int slot_a = writer.add(a);
  const int slot_bad = writer.add("/nonexistent-hk-dir/fleet-c.json");
  const int slot_b = writer.add(b);
  REQUIRE(slot_a != slot_b);
  writer.reserve(first, slot_a);
  writer.reserve(second, slot_b);
  // All three due at once: the thread takes each in turn. A submit skips while the thread holds
  // the lock, so the bad slot's count depends on whether its submit was taken.
  writer.submit(first, slot_a);
  const bool bad_submitted = writer.submit(first, slot_bad);
  writer.submit(second, slot_b);
  writer.write_now(first, slot_a);
  writer.write_now(first, slot_bad);
  writer.write_now(second, slot_b);
  CHECK(writer.failures(slot_a) == 0);
  CHECK(writer.failures(slot_b) == 0);
  CHECK(writer.failures(slot_bad) == (bad_submitted ? 2u : 1u));
  CHECK(hk::controller::load_checkpoint(a).state().C == first.state().C);
  CHECK(hk::controller::load_checkpoint(b).state().C == second.state().C);
  CHECK_FALSE(hk::controller::load_checkpoint(b).state().C == first.state().C);
  ::unlink(a.c_str());
  ::unlink(b.c_str());
}
