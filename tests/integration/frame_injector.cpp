// SPDX-License-Identifier: Apache-2.0
// Test peer for the controller's integration tests: publishes bad hk/sensors frames for a robot
// (another wire version, NaN, Inf, wrong length, wrong motor count, absurd magnitude), then watches
// hk/state for a while
// and reports whether any non-finite number ever appeared there.
//
//   hk_test_frame_injector --name N --sensors 3 --motors 3 [--watch 2] [--domain D]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "loopPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

bool all_finite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

}  // namespace

static int run(int argc, char** argv) {
  std::string name = "robot", profile = "default";
  int sensors = 3, motors = 3, domain = 0;
  double watch_s = 2.0;
  CLI::App app{"Test peer: injects bad sensor frames and checks hk/state stays finite.",
               "hk_test_frame_injector"};
  app.add_option("--name", name);
  app.add_option("--sensors", sensors);
  app.add_option("--motors", motors);
  app.add_option("--watch", watch_s);
  app.add_option("--domain", domain);
  app.add_option("--profile", profile);
  CLI11_PARSE(app, argc, argv);

  hk::common::DdsParticipant participant(domain, profile, "hk-test-injector/" + name);
  hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> writer(
      participant, hk::topics::kSensors, name, hk::common::loop_writer_qos(0.01));
  hk::common::TopicReader<hk::ControllerState, hk::ControllerStatePubSubType> states(
      participant, hk::topics::kState, name, hk::common::state_reader_qos());
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> bad_vectors = {
      std::vector<double>(static_cast<std::size_t>(sensors), nan),
      std::vector<double>(static_cast<std::size_t>(sensors), inf),
      std::vector<double>(static_cast<std::size_t>(sensors + 1), 0.1),
      std::vector<double>(static_cast<std::size_t>(sensors), 1e12),
  };
  hk::SensorFrame frame;
  frame.robot(name);
  int sent = 0;
  // First: right values of an older wire contract (version 1 frames had no wire_version).
  frame.wire_version(1);
  frame.motor_count(static_cast<uint16_t>(motors));
  frame.x(std::vector<double>(static_cast<std::size_t>(sensors), 0.1));
  frame.seq(1000000 + sent++);
  writer.write(frame);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  frame.wire_version(hk::WIRE_VERSION_CURRENT);
  for (int round = 0; round < 5; ++round) {
    for (const auto& x : bad_vectors) {
      frame.seq(1000000 + sent);
      frame.motor_count(static_cast<uint16_t>(motors));
      frame.x(x);
      writer.write(frame);
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    frame.seq(1000000 + sent);  // right values, wrong motor count
    frame.x(std::vector<double>(static_cast<std::size_t>(sensors), 0.1));
    frame.motor_count(static_cast<uint16_t>(motors + 1));
    writer.write(frame);
    ++sent;
  }
  int samples = 0, non_finite = 0;
  hk::ControllerState s;
  const std::int64_t end = hk::common::monotonic_ns() + static_cast<std::int64_t>(watch_s * 1e9);
  while (hk::common::monotonic_ns() < end) {
    states.wait(std::chrono::milliseconds(50));
    while (states.take(s)) {
      if (s.robot() != name) continue;
      ++samples;
      if (!all_finite(s.C()) || !all_finite(s.A()) || !all_finite(s.h()) || !all_finite(s.b()) ||
          !std::isfinite(s.E()) || !std::isfinite(s.xi_norm())) {
        ++non_finite;
      }
    }
  }
  std::printf("injected %d bad frames; state samples %d, non-finite %d, last rejected %llu\n", sent,
              samples, non_finite, static_cast<unsigned long long>(s.rejected_frames()));
  return samples > 0 && non_finite == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk_test_frame_injector: %s\n", e.what());
    return 2;
  }
}
