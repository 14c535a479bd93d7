// SPDX-License-Identifier: Apache-2.0
// A fleet controller (issue 16) shares one telemetry thread among its robots: its threads do
// not grow with the fleet, and that one thread still serves every robot's parameter requests.
// Real DDS: the controller node and a test plant on participants of their own, in one process
// (intra-process delivery off, as between processes).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/robot_roster.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/node/controller_node.hpp"
#include "loopPubSubTypes.h"
#include "paramsPubSubTypes.h"

namespace {

using hk::common::DdsParticipant;
using hk::common::RobotRoster;

int test_domain() {
  if (const char* d = std::getenv("HK_TEST_DOMAIN")) return std::atoi(d);
  return 100 + static_cast<int>(::getpid() % 100);
}

int threads_of_this_process() {
  int n = 0;
  for ([[maybe_unused]] const auto& t : std::filesystem::directory_iterator("/proc/self/task")) {
    ++n;
  }
  return n;
}

RobotRoster roster_of(const std::string& text) {
  RobotRoster r;
  REQUIRE(RobotRoster::parse(text, r).empty());
  return r;
}

hk::node::ControllerNodeConfig realtime_config() {
  hk::node::ControllerNodeConfig c;
  c.mode = hk::common::LoopMode::kRealtime;
  c.rate_hz = 50;
  return c;
}

// As between processes: Fast DDS's intra-process delivery off.
void no_intra_process_delivery() {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
}

// A test plant of every robot of `fleet`: frame k of each at every tick of its own loop, until
// `stop`; `last_sent` is the newest k.
class TestPlant {
 public:
  TestPlant(DdsParticipant& p, const RobotRoster& fleet, double rate_hz)
      : sensors_(p, hk::topics::kSensors, fleet.partitions(),
                 hk::common::loop_writer_qos(1.0 / rate_hz, fleet.size())),
        thread_([this, &fleet, rate_hz] { run(fleet, rate_hz); }) {}
  ~TestPlant() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  std::uint64_t last_sent() const { return last_sent_; }

 private:
  void run(const RobotRoster& fleet, double rate_hz) {
    hk::SensorFrame f;
    f.wire_version(hk::WIRE_VERSION_CURRENT);
    f.motor_count(2);
    f.x(std::vector<double>(2, 0.0));
    hk::common::FixedRateLoop loop(rate_hz);
    for (std::uint64_t seq = 1; !stop_; ++seq) {
      loop.wait_next();
      for (int i = 0; i < fleet.size(); ++i) {
        f.robot(fleet.name(i));
        f.seq(seq);
        f.x()[0] = 0.01 * static_cast<double>(i);
        sensors_.write(f);
      }
      last_sent_ = seq;
    }
  }
  hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> sensors_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> last_sent_{0};
  std::thread thread_;
};

// A realtime fleet controller of `robots` that ends after `steps` answers of every robot, and
// the participant of the test's plant and operator beside it.
struct FleetOnDds {
  FleetOnDds(const char* robots, std::uint64_t steps)
      : fleet(roster_of(robots)), config(with_steps(steps)), node(config, fleet, controller_side) {}
  static hk::node::ControllerNodeConfig with_steps(std::uint64_t steps) {
    auto c = realtime_config();
    c.steps = steps;
    return c;
  }
  bool intra_process_off = (no_intra_process_delivery(), true);
  DdsParticipant controller_side{test_domain(), "default", "test-fleet-controller"};
  DdsParticipant plant_side{test_domain(), "default", "test-fleet-plant"};
  const RobotRoster fleet;
  const hk::node::ControllerNodeConfig config;
  hk::node::ControllerNode node;
};

}  // namespace

TEST_CASE("AFleetControllersThreadsDoNotGrowWithItsRobots", "[fleet][node]") {
  no_intra_process_delivery();
  DdsParticipant participant(test_domain(), "default", "test-fleet-threads");
  const auto config = realtime_config();
  auto threads_with = [&](const char* robots) {
    hk::node::ControllerNode node(config, roster_of(robots), participant);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return threads_of_this_process();
  };
  threads_with("fleet:2");  // whatever Fast DDS starts once per participant
  const int two = threads_with("fleet:2");
  const int many = threads_with("fleet:64");
  INFO("threads with 2 robots " << two << ", with 64 robots " << many);
  CHECK(many <= two + 2);  // a thread of Fast DDS's may come and go meanwhile
  // With a checkpoint file per robot: one checkpoint thread for them all.
  auto with_files = realtime_config();
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hk-fleet-checkpoints-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  with_files.checkpoint_dir = dir.string();
  const auto threads_with_files = [&](const char* robots) {
    hk::node::ControllerNode node(with_files, roster_of(robots), participant);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return threads_of_this_process();
  };
  const int two_files = threads_with_files("fleet:2");
  const int many_files = threads_with_files("fleet:64");
  std::filesystem::remove_all(dir);
  INFO("with checkpoint files: " << two_files << " and " << many_files);
  CHECK(two_files <= two + 1 + 2);
  CHECK(many_files <= two_files + 2);
}

TEST_CASE("TheSharedTelemetryThreadAnswersEveryRobotsParameterRequests", "[fleet][node]") {
  FleetOnDds f("fleet:16", 150);
  const RobotRoster& fleet = f.fleet;
  DdsParticipant& plant_side = f.plant_side;
  hk::node::ControllerNode& node = f.node;

  hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> params(
      plant_side, hk::topics::kParams, fleet.partitions(),
      hk::common::params_writer_qos(fleet.size()));
  hk::common::TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType> statuses(
      plant_side, hk::topics::kParamStatus, fleet.partitions(), hk::common::params_reader_qos());

  TestPlant plant(plant_side, fleet, f.config.rate_hz);
  std::thread requests([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    for (int i = 0; i < fleet.size(); ++i) {
      hk::ParameterUpdate u;
      u.robot(fleet.name(i));
      u.request_id(100 + static_cast<std::uint64_t>(i));
      u.action(hk::PARAM_SET);
      u.name("eps_c");
      u.value(0.01 * (i + 1));
      u.apply_at_step(-1);
      params.write(u);
    }
  });
  node.run();
  plant.stop();
  requests.join();

  // Every robot answered its own request, with its own value, on its own key.
  std::map<std::string, hk::ParameterStatus> answered;
  const std::int64_t deadline = hk::common::monotonic_ns() + 5'000'000'000;
  hk::ParameterStatus s;
  while (hk::common::monotonic_ns() < deadline &&
         static_cast<int>(answered.size()) < fleet.size()) {
    statuses.wait(std::chrono::milliseconds(100));
    while (statuses.take(s)) answered[s.robot().to_string()] = s;
  }
  REQUIRE(static_cast<int>(answered.size()) == fleet.size());
  for (int i = 0; i < fleet.size(); ++i) {
    INFO("robot " << fleet.name(i));
    const auto& a = answered[fleet.name(i)];
    CHECK(a.request_id() == 100 + static_cast<std::uint64_t>(i));
    CHECK(a.result() == hk::PARAM_APPLIED);
    CHECK(a.value() == Approx(0.01 * (i + 1)));
  }
  const auto stats = node.stats();
  for (const auto& r : stats["per_robot"]) {
    INFO("robot " << r["name"]);
    CHECK(r["parameter_requests"] == 1);
  }
}

// The worst case for two loops at one rate: the test plant's loop starts with the controller's,
// so its frames arrive just as the controller ticks (some a period late, the one before lost).
// The controller moves its ticks half a period after the frames' arrival, and answers nearly all.
TEST_CASE("ARealtimeFleetControllerTicksOffThePlantsPhase", "[fleet][node]") {
  FleetOnDds f("fleet:8", 200);
  const RobotRoster& fleet = f.fleet;
  DdsParticipant& plant_side = f.plant_side;
  hk::node::ControllerNode& node = f.node;
  hk::common::TopicReader<hk::MotorFrame, hk::MotorFramePubSubType> motors(
      plant_side, hk::topics::kMotors, fleet.partitions(), hk::common::loop_reader_qos(64));

  std::atomic<bool> stop{false};
  TestPlant plant(plant_side, fleet, f.config.rate_hz);  // its loop starts with the node's
  std::map<std::string, std::set<std::uint64_t>> answered;
  std::thread answers([&] {
    hk::MotorFrame m;
    while (!stop) {
      motors.wait(std::chrono::milliseconds(50));
      while (motors.take(m)) answered[m.robot().to_string()].insert(m.seq());
    }
  });
  node.run();
  const std::uint64_t sent = plant.last_sent();
  plant.stop();
  stop = true;
  answers.join();

  CHECK(node.stats()["rephases"] == 1);  // once, at the first frames: never again in a steady run
  for (int i = 0; i < fleet.size(); ++i) {
    const auto& seqs = answered[fleet.name(i)];
    REQUIRE_FALSE(seqs.empty());
    const auto offered = static_cast<double>(std::min(sent, *seqs.rbegin()) - *seqs.begin() + 1);
    INFO("robot " << fleet.name(i) << ": " << seqs.size() << " of the " << offered
                  << " frames from its first answer on");
    CHECK(seqs.size() >= 0.9 * offered);
  }
}
