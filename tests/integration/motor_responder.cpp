// SPDX-License-Identifier: Apache-2.0
// Test peer for the plant's integration tests: a DDS participant that answers hk/sensors frames
// of one robot with hk/motors frames (seq echoed) holding a constant value, or NaN with --bad.
// It stands in for the controller only to exercise hk-plant's wire behaviour; it has no
// learning. Prints one line per run: answered frames, duplicates, gaps, last sensor vector.
//
//   hk_test_motor_responder --name N [--value 0.5] [--frames K] [--timeout S] [--bad] [--domain D]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "loopPubSubTypes.h"

static int run(int argc, char** argv) {
  std::string name = "robot", profile = "default";
  double value = 0.5, timeout_s = 30.0;
  std::uint64_t frames = 100;
  int domain = 0;
  bool bad = false;
  CLI::App app{"Test peer: answers hk/sensors frames of one robot with constant hk/motors frames.",
               "hk_test_motor_responder"};
  app.add_option("--name", name, "robot to answer");
  app.add_option("--value", value, "motor value sent on every motor");
  app.add_option("--frames", frames, "answer this many distinct frames, then stop");
  app.add_option("--timeout", timeout_s, "give up after this many seconds");
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--profile", profile, "DDS profile");
  app.add_flag("--bad", bad, "send NaN motor values");
  CLI11_PARSE(app, argc, argv);
  hk::common::install_shutdown_handlers();

  hk::common::DdsParticipant participant(domain, profile, "hk-test-responder/" + name);
  hk::common::TopicReader<hk::SensorFrame, hk::SensorFramePubSubType> sensors(
      participant, hk::topics::kSensors, name, hk::common::loop_reader_qos());
  hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType> motors(
      participant, hk::topics::kMotors, name, hk::common::loop_writer_qos(0.01));

  std::set<std::uint64_t> seen;
  std::uint64_t duplicates = 0;
  hk::SensorFrame frame;
  hk::MotorFrame answer;
  answer.robot(name);
  answer.wire_version(hk::WIRE_VERSION_CURRENT);
  const std::int64_t end = hk::common::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (seen.size() < frames && hk::common::monotonic_ns() < end &&
         !hk::common::shutdown_requested()) {
    sensors.wait(std::chrono::milliseconds(100));
    while (sensors.take(frame)) {
      if (frame.robot() != name) continue;
      if (!seen.insert(frame.seq()).second) ++duplicates;
      answer.seq(frame.seq());
      answer.y().assign(frame.motor_count(),
                        bad ? std::numeric_limits<double>::quiet_NaN() : value);
      motors.write(answer);
    }
  }
  // Linger: a last answer lost on the way is asked for again; and shared-memory samples must
  // be read before their writer's segment goes.
  const std::int64_t linger_end = hk::common::monotonic_ns() + 500000000LL;
  while (hk::common::monotonic_ns() < linger_end) {
    sensors.wait(std::chrono::milliseconds(50));
    while (sensors.take(frame)) {
      if (frame.robot() == name && answer.seq() == frame.seq()) motors.write(answer);
    }
  }
  const std::uint64_t first = seen.empty() ? 0 : *seen.begin();
  const std::uint64_t last = seen.empty() ? 0 : *seen.rbegin();
  const std::uint64_t gaps = seen.empty() ? 0 : (last - first + 1) - seen.size();
  std::printf("answered %zu first %llu last %llu duplicates %llu gaps %llu x", seen.size(),
              static_cast<unsigned long long>(first), static_cast<unsigned long long>(last),
              static_cast<unsigned long long>(duplicates), static_cast<unsigned long long>(gaps));
  for (double v : frame.x()) std::printf(" %.4f", v);
  std::printf("\n");
  return seen.size() >= frames ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk_test_motor_responder: %s\n", e.what());
    return 2;
  }
}
