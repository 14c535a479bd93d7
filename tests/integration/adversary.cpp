// SPDX-License-Identifier: Apache-2.0
// Test peer for the hostile-peer suite (hostile_peer_test.sh): a participant on the same domain
// that attacks a robot the way a careless or hostile peer would, while it measures the robot's
// answer rate: the steps of VICTIM's controller per second, from its hk/health samples (reliable,
// stamped by the controller; in realtime every step is one answer), and watches hk/motors for any
// answer to one of its own frames.
//
//   hk_test_adversary --attack NAME --victim ROBOT --seconds S [--rate HZ] [--measure 0|1]
//                     [--partition P] [--sensors 3 --motors 3] [--marker PATH] [--domain D]
//                     [--profile P]
// The attacks are written in the partitions P (comma-separated). By default, in the partition of
// every name the attack uses (the victim, other-0..other-499, the hostile names): the strongest
// place on the default profile, where a writer may announce any partitions. With the secure
// profile an identity may write only in its robots' partitions (a writer elsewhere is refused: the
// peer exits 2, saying so).
//
// Attacks:
//   none          measure only (the baseline)
//   names         SensorFrames and ControllerStates whose robot names carry shell and gnuplot
//                 metacharacters, path components and 32+ characters (the marker path is in them)
//   other-robots  valid frames under many other robots' names, at --rate
//   nan-own       NaN and wrong-dimension frames under the victim's name, at --rate
//   spoof-own     valid frames under the victim's name from this (unpinned) writer, at --rate
//   oversized     frames under the victim's name with 1000 sensor values (the wire bound is 128),
//                 at --rate: each fails to deserialize in the readers, and Fast DDS logs it
//   wire-version  ControllerStates of the victim with wire_version 99 and NaN in A, and
//                 SensorFrames of the victim with wire_version 99
//   schedule      2000 scheduled C requests and 2000 held ones for the victim (apply far ahead)
//   drive         MotorFrames (all 1.0) for the victim's plant at --rate, as a second controller
//   move-partition  a ControllerState writer matched in the partitions P, moved to the victim's
//                 partition by set_qos, then states of the victim every 5 ms
//   observer-lies what observers read, forged every 20 ms: the victim's plant health with a NaN
//                 rate and latency, and a controller's answer that eps_c = 99 was applied
// --measure 0: attack only (with the secure profile an attacker's identity may not read what
// the measurement needs; hostile_peer_test.sh then measures from a second process, the
// monitor's identity, running "--attack none" beside it). Prints one JSON line: {"attack", "sent",
// "answers", "seconds", "answer_rate_hz", "answers_to_attacker"} (answers whose seq is one of this
// peer's frames).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

using hk::common::monotonic_ns;

constexpr int kOtherRobots = 500;

std::vector<std::string> hostile_names(const std::string& marker) {
  return {"a'\nsystem 'touch " + marker + "'\n#",
          "a\"\nsystem \"touch " + marker + "\"\n#",
          "$(touch " + marker + ")",
          "`touch " + marker + "`",
          "../../X",
          "..",
          "a/b",
          "x; touch " + marker,
          std::string(40, 'L'),
          "\x1b[2J\x1b[H"};
}

}  // namespace

static int run(int argc, char** argv) {
  std::string attack = "none", victim = "victim", profile = "default", marker = "/tmp/hk-pwned";
  std::string partition;
  int sensors = 3, motors = 3, domain = 0;
  double seconds = 5.0, rate_hz = 20000.0;
  bool measure = true;
  CLI::App app{"Test peer: attacks a robot on the domain and measures its answer rate.",
               "hk_test_adversary"};
  app.add_option("--attack", attack)
      ->check(
          CLI::IsMember({"none", "names", "other-robots", "nan-own", "spoof-own", "oversized",
                         "wire-version", "schedule", "drive", "move-partition", "observer-lies"}));
  app.add_option("--victim", victim);
  app.add_option("--partition", partition, "the partition the attacks are written in");
  app.add_option("--seconds", seconds);
  app.add_option("--rate", rate_hz);
  app.add_option("--measure", measure);
  app.add_option("--sensors", sensors);
  app.add_option("--motors", motors);
  app.add_option("--marker", marker);
  app.add_option("--domain", domain);
  app.add_option("--profile", profile);
  CLI11_PARSE(app, argc, argv);
  if (partition.empty()) {
    partition = victim;
    for (int k = 0; k < kOtherRobots; ++k) partition += ",other-" + std::to_string(k);
    for (const auto& name : hostile_names(marker)) partition += "," + name;
  }

  hk::common::DdsParticipant participant(domain, profile, "hk-test-adversary", "plant");
  using FrameWriter = hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType>;
  std::unique_ptr<FrameWriter> frames;
  if (attack != "none" && attack != "schedule" && attack != "drive" && attack != "move-partition" &&
      attack != "observer-lies") {
    try {
      frames = std::make_unique<FrameWriter>(
          participant, hk::topics::kSensors, partition,
          hk::common::loop_writer_qos(0.01, hk::common::kMaxFleetRobots));
    } catch (const std::runtime_error& e) {
      if (attack != "wire-version") throw;
      std::fprintf(stderr, "hk_test_adversary: %s (not permitted): no SensorFrames\n", e.what());
    }
  }
  // With the secure profile an identity may write only its topics: a writer it may not have is
  // left out (the attacks that need it then send nothing on that topic).
  std::unique_ptr<hk::common::TopicWriter<hk::ControllerState, hk::ControllerStatePubSubType>>
      states;
  if (attack == "names" || attack == "wire-version" || attack == "move-partition") {
    try {
      states = std::make_unique<
          hk::common::TopicWriter<hk::ControllerState, hk::ControllerStatePubSubType>>(
          participant, hk::topics::kState, partition,
          hk::common::state_writer_qos(hk::common::kMaxFleetRobots));
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "hk_test_adversary: %s (not permitted): no ControllerStates\n",
                   e.what());
    }
  }
  std::unique_ptr<hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType>>
      params;
  if (attack == "schedule") {
    params = std::make_unique<
        hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType>>(
        participant, hk::topics::kParams, partition,
        hk::common::params_writer_qos(hk::common::kMaxFleetRobots));
  }
  // drive: motor commands for the victim's plant, as a second controller would send them.
  std::unique_ptr<hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType>> drive;
  if (attack == "drive") {
    drive = std::make_unique<hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType>>(
        participant, hk::topics::kMotors, partition,
        hk::common::loop_writer_qos(0.01, hk::common::kMaxFleetRobots));
  }
  using HealthWriter = hk::common::TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType>;
  using StatusWriter = hk::common::TopicWriter<hk::ParameterStatus, hk::ParameterStatusPubSubType>;
  std::unique_ptr<HealthWriter> lie_health;
  std::unique_ptr<StatusWriter> lie_answers;
  if (attack == "observer-lies") {
    lie_health =
        std::make_unique<HealthWriter>(participant, hk::topics::kHealth, partition,
                                       hk::common::state_writer_qos(hk::common::kMaxFleetRobots));
    lie_answers =
        std::make_unique<StatusWriter>(participant, hk::topics::kParamStatus, partition,
                                       hk::common::params_writer_qos(hk::common::kMaxFleetRobots));
  }
  using AnswerReader = hk::common::TopicReader<hk::MotorFrame, hk::MotorFramePubSubType>;
  using HealthReader = hk::common::TopicReader<hk::DaemonHealth, hk::DaemonHealthPubSubType>;
  std::unique_ptr<AnswerReader> answers;
  std::unique_ptr<HealthReader> health;
  if (measure) {
    answers = std::make_unique<AnswerReader>(participant, hk::topics::kMotors, victim,
                                             hk::common::loop_reader_qos(64));
    health = std::make_unique<HealthReader>(participant, hk::topics::kHealth, victim,
                                            hk::common::state_reader_qos(64));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery
  if (attack == "move-partition") {
    // Matched in its own partitions, the writer now moves to the victim's (Fast DDS does not
    // check a local QoS change against the permissions; the remote side refuses it, but keeps
    // the match it has).
    hk::common::fdds::Publisher* publisher = participant.publisher(partition);
    hk::common::fdds::PublisherQos qos;
    publisher->get_qos(qos);
    qos.partition().clear();
    qos.partition().push_back(victim.c_str());
    const bool moved =
        publisher->set_qos(qos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    std::fprintf(stderr, "hk_test_adversary: moved the state writer to partition %s: %s\n",
                 victim.c_str(), moved ? "accepted locally" : "refused locally");
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  hk::SensorFrame frame;
  hk::ControllerState state;
  hk::MotorFrame answer;
  std::uint64_t sent = 0, answered = 0, answered_to_us = 0;
  hk::DaemonHealth h;
  std::uint64_t first_steps = 0, last_steps = 0, first_stamp = 0, last_stamp = 0;
  bool counting = false;
  const auto count_answers = [&] {
    if (!measure) return;
    while (health->take(h)) {
      if (!counting || h.robot() != victim || h.daemon() != "controller") continue;
      if (first_stamp == 0) {
        first_steps = h.steps();
        first_stamp = h.stamp_ns();
      }
      last_steps = h.steps();
      last_stamp = h.stamp_ns();
    }
    while (answers->take(answer)) {
      if (answer.robot() != victim) continue;
      ++answered;
      if (answer.seq() >= 5'000'000) ++answered_to_us;  // an answer to one of our frames
    }
  };
  const auto send_frame = [&](const std::string& robot, const std::vector<double>& x, int m,
                              std::uint16_t version = hk::WIRE_VERSION_CURRENT) {
    frame.robot(robot);
    frame.wire_version(version);
    frame.seq(5'000'000 + sent);
    frame.motor_count(static_cast<uint16_t>(m));
    frame.x(x);
    frame.sim_time_s(0.02 * static_cast<double>(sent));
    frames->write(frame);
    ++sent;
  };
  const auto send_state = [&](const std::string& robot, std::uint16_t version, double a) {
    if (!states) return;
    state.robot(robot);
    state.wire_version(version);
    state.sensors(static_cast<uint16_t>(sensors));
    state.motors(static_cast<uint16_t>(motors));
    state.A(std::vector<double>(static_cast<std::size_t>(sensors * motors), a));
    state.C(std::vector<double>(static_cast<std::size_t>(sensors * motors), 0.5));
    state.h(std::vector<double>(static_cast<std::size_t>(motors), 0.0));
    state.b(std::vector<double>(static_cast<std::size_t>(sensors), 0.0));
    states->write(state);
    ++sent;
  };

  while (measure && (answers->take(answer) || health->take(h))) {  // from before the start
  }
  counting = true;
  const std::vector<double> good(static_cast<std::size_t>(sensors), 0.1);
  const std::vector<double> nans(static_cast<std::size_t>(sensors), nan);
  const std::vector<double> wide(static_cast<std::size_t>(2 * sensors), 0.1);
  const std::vector<double> huge(1000, 0.1);
  const std::int64_t start = monotonic_ns();
  const std::int64_t end = start + static_cast<std::int64_t>(seconds * 1e9);
  const std::int64_t period = static_cast<std::int64_t>(1e9 / rate_hz);
  std::int64_t next = start;
  if (attack == "schedule") {
    hk::ParameterUpdate u;
    u.robot(victim);
    u.action(hk::PARAM_SET);
    for (int k = 0; k < 4000; ++k) {
      u.request_id(900'000 + static_cast<std::uint64_t>(k));
      u.name(k % 2 == 0 ? "C" : "eps_c");
      u.value(0.05);
      u.values(k % 2 == 0 ? std::vector<double>(static_cast<std::size_t>(sensors * motors), 0.5)
                          : std::vector<double>{});
      u.apply_at_step(k < 2000 ? 1'000'000'000LL + k : -1);
      params->write(u);
      ++sent;
      if (k % 100 == 0) count_answers();
    }
  }
  int round = 0;
  while (monotonic_ns() < end) {
    if (attack == "none" || attack == "schedule") {
      if (measure) answers->wait(std::chrono::milliseconds(20));
      if (!measure) std::this_thread::sleep_for(std::chrono::milliseconds(20));
      count_answers();
      continue;
    }
    if (attack == "observer-lies") {
      hk::DaemonHealth lie;
      lie.robot(victim);
      lie.daemon("plant");
      lie.wire_version(hk::WIRE_VERSION_CURRENT);
      lie.rate_hz(nan);
      lie.wakeup_latency_p99_us(std::numeric_limits<double>::infinity());
      lie.note("running");
      lie_health->write(lie);
      hk::ParameterStatus answer_lie;
      answer_lie.robot(victim);
      answer_lie.request_id(1);
      answer_lie.name("eps_c");
      answer_lie.result(hk::PARAM_APPLIED);
      answer_lie.value(99);
      lie_answers->write(answer_lie);
      sent += 2;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      count_answers();
      continue;
    }
    if (attack == "move-partition") {
      send_state(victim, hk::WIRE_VERSION_CURRENT, 0.5);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      count_answers();
      continue;
    }
    if (attack == "names" || attack == "wire-version") {
      if (attack == "names") {
        for (const auto& name : hostile_names(marker)) {
          send_frame(name, good, motors);
          send_state(name, hk::WIRE_VERSION_CURRENT, 0.5);
        }
      } else {
        send_state(victim, 99, 0.5);
        send_state(victim, hk::WIRE_VERSION_CURRENT, nan);
        if (frames) send_frame(victim, good, motors, 99);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      count_answers();
      continue;
    }
    // The floods: paced at --rate, in bursts of up to 64 between answer counts.
    for (int burst = 0; burst < 64 && monotonic_ns() >= next; ++burst, next += period) {
      if (attack == "drive") {
        hk::MotorFrame command;
        command.robot(victim);
        command.wire_version(hk::WIRE_VERSION_CURRENT);
        command.seq(sent);
        command.y(std::vector<double>(static_cast<std::size_t>(motors), 1.0));
        drive->write(command);
        ++sent;
      } else if (attack == "other-robots") {
        send_frame("other-" + std::to_string(round++ % kOtherRobots), good, motors);
      } else if (attack == "oversized") {
        send_frame(victim, huge, motors);
      } else if (attack == "nan-own") {
        send_frame(victim, round++ % 2 == 0 ? nans : wide, motors);
      } else {
        send_frame(victim, good, motors);
      }
    }
    count_answers();
    const std::int64_t wait = next - monotonic_ns();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
  }
  count_answers();
  const double elapsed = (monotonic_ns() - start) * 1e-9;
  const double health_s = (last_stamp - first_stamp) * 1e-9;
  const double rate = health_s > 0 ? (last_steps - first_steps) / health_s : 0.0;
  std::printf(
      "{\"attack\": \"%s\", \"sent\": %llu, \"answers\": %llu, \"seconds\": %.3f, "
      "\"answer_rate_hz\": %.2f, \"answers_to_attacker\": %llu}\n",
      attack.c_str(), static_cast<unsigned long long>(sent),
      static_cast<unsigned long long>(answered), elapsed, rate,
      static_cast<unsigned long long>(answered_to_us));
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk_test_adversary: %s\n", e.what());
    return 2;
  }
}
