// SPDX-License-Identifier: Apache-2.0
// Bare Fast DDS ping-pong: the baseline of the runtime benchmark. Same participant profile, same
// QoS and the same types and payload as the sensorimotor loop (a SensorFrame out, a MotorFrame
// back), but no plant and no controller behind them.
//
//   hk_dds_ping_pong --role pong [--domain D] [--seconds S]
//   hk_dds_ping_pong --role ping [--domain D] [--iterations N] [--payload 3] [--out FILE.json]

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "hk/common/atomic_file.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/latency_histogram.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_qos.hpp"
#include "loopPubSubTypes.h"

int main(int argc, char** argv) {
  std::string role, profile = "default", out;
  int domain = 0, payload = 3;
  std::uint64_t iterations = 3000;
  double seconds = 60;
  CLI::App app{"Bare DDS ping-pong with the loop's types and QoS (benchmark baseline).",
               "hk_dds_ping_pong"};
  app.add_option("--role", role, "ping or pong")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain", domain);
  app.add_option("--profile", profile);
  app.add_option("--iterations", iterations);
  app.add_option("--payload", payload, "doubles per message");
  app.add_option("--seconds", seconds, "pong: stop after this long");
  app.add_option("--out", out, "ping: JSON results");
  CLI11_PARSE(app, argc, argv);
  hk::common::install_shutdown_handlers();

  hk::common::DdsParticipant participant(domain, profile, "hk-bench-" + role);
  hk::SensorFrame ping;
  hk::MotorFrame pong;
  ping.robot("bench");
  pong.robot("bench");
  ping.wire_version(hk::WIRE_VERSION_CURRENT);
  pong.wire_version(hk::WIRE_VERSION_CURRENT);

  if (role == "pong") {
    hk::common::TopicReader<hk::SensorFrame, hk::SensorFramePubSubType> ping_reader(
        participant, "bench/ping", "bench", hk::common::loop_reader_qos());
    hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType> pong_writer(
        participant, "bench/pong", "bench", hk::common::loop_writer_qos(0.01));
    const std::int64_t end = hk::common::monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
    while (hk::common::monotonic_ns() < end && !hk::common::shutdown_requested()) {
      ping_reader.wait(std::chrono::milliseconds(100));
      while (ping_reader.take(ping)) {
        pong.seq(ping.seq());
        pong.y().assign(ping.x().begin(), ping.x().end());
        pong_writer.write(pong);
      }
    }
    return 0;
  }

  hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> ping_writer(
      participant, "bench/ping", "bench", hk::common::loop_writer_qos(0.01));
  hk::common::TopicReader<hk::MotorFrame, hk::MotorFramePubSubType> pong_reader(
      participant, "bench/pong", "bench", hk::common::loop_reader_qos());
  // Ping: wait until the pong side is there, then measure round trips one at a time.
  while (ping_writer.matched_readers() == 0 && !hk::common::shutdown_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ping.x(std::vector<double>(static_cast<std::size_t>(payload), 0.5));
  ping.motor_count(static_cast<uint16_t>(payload));
  hk::common::LatencyHistogram rtt;
  const std::int64_t start = hk::common::monotonic_ns();
  std::uint64_t lost = 0;
  for (std::uint64_t k = 0; k < iterations && !hk::common::shutdown_requested(); ++k) {
    ping.seq(k);
    const std::int64_t sent = hk::common::monotonic_ns();
    ping_writer.write(ping);
    bool answered = false;
    while (!answered) {
      if (!pong_reader.wait(std::chrono::milliseconds(200))) {
        ++lost;
        ping_writer.write(ping);
        continue;
      }
      while (pong_reader.take(pong)) answered = answered || pong.seq() == k;
    }
    rtt.record(hk::common::monotonic_ns() - sent);
  }
  const double wall = (hk::common::monotonic_ns() - start) * 1e-9;
  const nlohmann::json result = {{"iterations", iterations},
                                 {"payload_doubles", payload},
                                 {"profile", profile},
                                 {"round_trip_p50_us", rtt.quantile_us(0.5)},
                                 {"round_trip_p99_us", rtt.quantile_us(0.99)},
                                 {"round_trip_max_us", rtt.max_ns() / 1000.0},
                                 {"round_trips_per_s", iterations / wall},
                                 {"resends", lost}};
  std::printf("%s\n", result.dump().c_str());
  if (!out.empty()) hk::common::write_file_atomically(out, result.dump(2) + "\n");
  return 0;
}
