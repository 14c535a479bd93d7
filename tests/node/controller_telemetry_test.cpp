// SPDX-License-Identifier: Apache-2.0
// A controller's telemetry takes at most kTakesPerPass samples of hk/params in one pass of its
// thread (controller_telemetry.cpp): a fleet's robots share that thread, and a flood in one
// robot's partition, keyed for other robots (which no writer quota charges), must not hold it
// from the others. Real DDS: the telemetry on one participant, the flooding writer on another, in
// one process (intra-process delivery off, as between processes). The thread is never started:
// the test runs its passes itself, so it counts what one pass takes.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "hk/common/daemon_telemetry.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/node/controller_telemetry.hpp"
#include "paramsPubSubTypes.h"

namespace {

int test_domain() {
  if (const char* d = std::getenv("HK_TEST_DOMAIN")) return std::atoi(d);
  return 100 + static_cast<int>(::getpid() % 100);
}

hk::ParameterUpdate request_for(const std::string& robot, std::uint64_t id) {
  hk::ParameterUpdate u;
  u.robot(robot);
  u.request_id(id);
  u.action(hk::PARAM_SET);
  u.name("eps_c");
  u.value(0.05);
  u.apply_at_step(-1);
  return u;
}

}  // namespace

TEST_CASE("OnePassOfTheTelemetryTakesABoundedShareOfARequestFlood", "[node][hostile]") {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
  hk::common::DdsParticipant controller_side(test_domain(), "default", "test-telemetry");
  hk::common::DdsParticipant hostile_side(test_domain(), "default", "test-telemetry-flood");

  hk::node::ControllerNodeConfig config;
  config.mode = hk::common::LoopMode::kRealtime;
  config.name = "a";
  hk::common::DaemonTelemetry thread("hk-controller", "a", hk::common::HandoffWait::kNever);
  hk::node::ControllerTelemetry telemetry(config, controller_side, &thread);

  // The reader holds robot a and 63 keys more, 32 samples each: fill them all in a's partition.
  constexpr int kOtherKeys = hk::common::kParamsReaderInstances - 1, kDepth = 32;
  hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> flood(
      hostile_side, hk::topics::kParams, "a",
      hk::common::params_writer_qos(hk::common::kParamsReaderInstances));
  const std::int64_t matched_by = hk::common::monotonic_ns() + 10'000'000'000;
  while (flood.matched_readers() == 0 && hk::common::monotonic_ns() < matched_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(flood.matched_readers() == 1);
  std::uint64_t id = 0;
  for (int k = 0; k < kOtherKeys; ++k) {
    for (int d = 0; d < kDepth; ++d) {
      auto u = request_for("x" + std::to_string(k), ++id);
      REQUIRE(flood.write(u));
    }
  }
  auto good = request_for("a", ++id);  // last: behind the whole flood in the history
  REQUIRE(flood.write(good));
  REQUIRE(flood.wait_for_acknowledgments(std::chrono::seconds(10)));

  const char* kind = "parameter request for another robot";
  hk::controller::ParameterRequest taken;
  telemetry.serve(hk::common::monotonic_ns());
  CHECK(telemetry.rejections().total(kind) == 64);  // kTakesPerPass
  telemetry.serve(hk::common::monotonic_ns());
  CHECK(telemetry.rejections().total(kind) == 128);

  // The flood drains over later passes, never more than a pass's share at once, and the robot's
  // own request comes through (Fast DDS hands the instances' samples out in its own order, so
  // not necessarily last).
  constexpr std::uint64_t kFlood = kOtherKeys * kDepth;
  int passes = 2;
  bool got = telemetry.take_request(taken);
  if (got) CHECK(taken.id == good.request_id());
  std::uint64_t before = telemetry.rejections().total(kind);
  while ((!got || before < kFlood) && passes < 100) {
    telemetry.serve(hk::common::monotonic_ns());
    ++passes;
    const std::uint64_t now_taken = telemetry.rejections().total(kind);
    CHECK(now_taken - before <= 64);
    before = now_taken;
    if (!got && telemetry.take_request(taken)) {
      got = true;
      CHECK(taken.id == good.request_id());
    }
  }
  CHECK(got);
  CHECK(before == kFlood);
  CHECK(passes >= static_cast<int>(kFlood / 64));
  CHECK(telemetry.requests_seen() == 1);
}
