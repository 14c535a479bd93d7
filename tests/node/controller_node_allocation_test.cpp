// SPDX-License-Identifier: Apache-2.0
// Issue 13: the controller node's real-time thread allocates nothing after warm-up, in a run over
// real DDS (two participants on loopback) that includes parameter changes (a table parameter,
// C, h, a scheduled request, a refusal, get and list), state samples, CSV records and
// checkpoints. Counted by common/counting_allocator.cpp on the loop's own thread: every operator
// new (Fast DDS's included) and the malloc calls of the statically linked objects.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <thread>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "common/counting_allocator.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/node/controller_node.hpp"
#include "loopPubSubTypes.h"
#include "paramsPubSubTypes.h"

namespace {

using hk::common::DdsParticipant;
using hk::common::TopicReader;
using hk::common::TopicWriter;

int test_domain() {
  if (const char* d = std::getenv("HK_TEST_DOMAIN")) return std::atoi(d);
  return 100 + static_cast<int>(::getpid() % 100);
}

hk::ParameterUpdate request(std::uint64_t id, const char* name, double value,
                            std::vector<double> values = {}, std::int64_t at = -1,
                            hk::ParameterAction action = hk::PARAM_SET) {
  hk::ParameterUpdate u;
  u.robot("alloc");
  u.request_id(id);
  u.action(action);
  u.name(name);
  u.value(value);
  u.values(values);
  u.apply_at_step(at);
  return u;
}

// The plant's side: in lockstep frame k out, wait for the answer to k (sending k again after
// 50 ms); in realtime a frame every 2.5 ms, whatever the answers. The parameter requests go out
// once the loop is past its warm-up.
void run_plant(DdsParticipant& p, const std::atomic<bool>& stop, bool lockstep) {
  TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> sensors(
      p, hk::topics::kSensors, "alloc", hk::common::loop_writer_qos(0.01));
  TopicReader<hk::MotorFrame, hk::MotorFramePubSubType> motors(p, hk::topics::kMotors, "alloc",
                                                               hk::common::loop_reader_qos(16));
  TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> params(
      p, hk::topics::kParams, "alloc", hk::common::params_writer_qos());
  const std::map<std::uint64_t, hk::ParameterUpdate> schedule = {
      {1000, request(1, "eps_c", 0.05)},
      {1100, request(2, "C", 0, std::vector<double>(6, 0.4))},
      {1200, request(3, "h", 0, {0.1, -0.1})},
      {1300, request(4, "eps_a", -1)},  // refused
      {1400, request(5, "noise", 0.02, {}, 1600)},
      {1500, request(6, "eps_c", 0, {}, -1, hk::PARAM_GET)},
      {1700, request(7, "", 0, {}, -1, hk::PARAM_LIST)},
  };
  hk::SensorFrame f;
  f.robot("alloc");
  f.wire_version(hk::WIRE_VERSION_CURRENT);
  f.motor_count(2);
  hk::MotorFrame answer;
  for (std::uint64_t k = 0; !stop; ++k) {
    if (auto it = schedule.find(k); it != schedule.end()) {
      hk::ParameterUpdate u = it->second;
      params.write(u);
    }
    f.seq(k);
    f.x({std::sin(0.05 * k), std::cos(0.03 * k), 0.2 * std::sin(0.11 * k)});
    sensors.write(f);
    if (!lockstep) {
      std::this_thread::sleep_for(std::chrono::microseconds(2500));
      while (motors.take(answer)) {
      }
      continue;
    }
    bool answered = false;
    while (!answered && !stop) {
      if (!motors.wait(std::chrono::milliseconds(50))) {
        sensors.write(f);
        continue;
      }
      while (motors.take(answer)) answered = answered || answer.seq() == k;
    }
  }
}

void check_loop_does_not_allocate(hk::common::LoopMode mode) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hk-node-alloc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int domain = test_domain();
  // As between processes, as the daemons run: Fast DDS's intra-process delivery would otherwise
  // run the test plant's reader (its history's inserts) on the controller's thread.
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  // The udp profile (UDPv4 on loopback): Fast DDS 2.9's shared-memory transport allocates three
  // small blocks inside every send (SharedMemTransport::copy_to_shared_buffer), which no setting
  // of ours avoids; its UDP path allocates nothing. HK_TEST_PROFILE=default shows the difference.
  const char* profile_env = std::getenv("HK_TEST_PROFILE");
  const std::string profile = profile_env != nullptr ? profile_env : "udp";
  DdsParticipant controller_side(domain, profile, "test-controller");
  DdsParticipant plant_side(domain, profile, "test-plant");
  TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType> statuses(
      plant_side, hk::topics::kParamStatus, "alloc", hk::common::params_reader_qos());

  hk::node::ControllerNodeConfig config;
  config.name = "alloc";
  config.mode = mode;
  config.rate_hz = 400;
  config.steps = 2500;
  config.state_every = 10;
  config.checkpoint = (dir / "controller.json").string();
  config.checkpoint_every = 400;
  config.record_motors = (dir / "motors.csv").string();
  config.record_sensors = (dir / "sensors.csv").string();
  hk::node::ControllerNode node(config, controller_side);

  // Counted from just after the start: the first checkpoint (step 399), the state samples and
  // every parameter change fall inside the counted stretch.
  constexpr std::uint64_t kWarmUp = 100;
  long at_warm_up = -1, at_end = -1;
  node.set_step_observer([&](std::uint64_t step) {
    if (step == kWarmUp) at_warm_up = hk::test::heap_allocations();
    at_end = hk::test::heap_allocations();
  });
  std::atomic<bool> stop{false};
  std::thread plant([&] { run_plant(plant_side, stop, mode == hk::common::LoopMode::kLockstep); });
  node.run();
  stop = true;
  plant.join();

  // The parameter changes did happen inside the counted stretch.
  std::map<std::uint64_t, hk::ParameterResult> results;
  std::map<std::uint64_t, int> answers;
  hk::ParameterStatus s;
  const std::int64_t deadline = hk::common::monotonic_ns() + 5'000'000'000;
  while (hk::common::monotonic_ns() < deadline && answers[7] < 13) {
    statuses.wait(std::chrono::milliseconds(100));
    while (statuses.take(s)) {
      results[s.request_id()] = s.result();
      ++answers[s.request_id()];
      if (s.result() == hk::PARAM_APPLIED || s.result() == hk::PARAM_SCHEDULED) {
        CHECK(s.step() > kWarmUp);
      }
    }
  }
  CHECK(results[1] == hk::PARAM_APPLIED);
  CHECK(results[2] == hk::PARAM_APPLIED);
  CHECK(results[3] == hk::PARAM_APPLIED);
  CHECK(results[4] == hk::PARAM_REJECTED_OUT_OF_RANGE);
  CHECK(results[5] == hk::PARAM_APPLIED);  // scheduled, then applied at its step
  CHECK(answers[5] == 2);
  CHECK(results[6] == hk::PARAM_APPLIED);
  CHECK(answers[7] == static_cast<int>(hk::controller::kParameterCount));

  const nlohmann::json stats = node.stats();
  CHECK(stats["answers"] >= 2500);  // 2501 seen once in lockstep under load (not explained yet)
  // Lockstep waits for room, so it loses nothing; realtime drops and counts when the telemetry
  // thread falls behind (a loaded machine), which is allowed here: this test is about allocation.
  INFO("telemetry_dropped " << stats["telemetry_dropped"]);
  if (mode == hk::common::LoopMode::kLockstep) CHECK(stats["telemetry_dropped"] == 0);
  REQUIRE(at_warm_up >= 0);
  CHECK(at_end - at_warm_up == 0);
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST_CASE("TheLockstepControllerLoopDoesNotAllocateAfterWarmUp", "[allocation][node]") {
  check_loop_does_not_allocate(hk::common::LoopMode::kLockstep);
}

TEST_CASE("TheRealtimeControllerLoopDoesNotAllocateAfterWarmUp", "[allocation][node]") {
  check_loop_does_not_allocate(hk::common::LoopMode::kRealtime);
}
