// SPDX-License-Identifier: Apache-2.0
#include "hk/node/controller_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include "bounds.h"
#include "hk/common/daemon_log.hpp"
#include "hk/common/loop_stats_json.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/common/writer_table_json.hpp"
#include "hk/controller/sensor_frame_check.hpp"

namespace hk::node {

using hk::common::HandoffWait;
using hk::common::LogLevel;
using hk::common::LoopMode;

namespace {

// One config per robot: the shared one with the robot's name and, in a fleet, its checkpoint
// file in the checkpoint directory (robot names are safe path components: robot_name.hpp).
std::vector<ControllerNodeConfig> robot_configs(const ControllerNodeConfig& shared,
                                                const hk::common::RobotRoster& roster) {
  if (roster.size() > 1 && (!shared.record_sensors.empty() || !shared.record_motors.empty())) {
    throw std::invalid_argument(
        "--record-sensors and --record-motors record one robot, not a "
        "fleet");
  }
  if (roster.size() > 1 && !shared.checkpoint.empty()) {
    throw std::invalid_argument("a fleet keeps one checkpoint per robot: --checkpoint-dir DIR");
  }
  if (!shared.checkpoint.empty() && !shared.checkpoint_dir.empty()) {
    throw std::invalid_argument("--checkpoint and --checkpoint-dir exclude each other");
  }
  std::vector<ControllerNodeConfig> configs;
  for (int i = 0; i < roster.size(); ++i) {
    ControllerNodeConfig c = shared;
    c.name = roster.name(i);
    if (!shared.checkpoint_dir.empty()) {
      c.checkpoint = hk::common::robot_directory(shared.checkpoint_dir, c.name) + ".json";
    }
    configs.push_back(std::move(c));
  }
  return configs;
}

}  // namespace

ControllerNode::ControllerNode(const ControllerNodeConfig& config,
                               hk::common::DdsParticipant& participant)
    : ControllerNode(config, hk::common::RobotRoster::of_one(config.name), participant) {}

ControllerNode::ControllerNode(const ControllerNodeConfig& config,
                               const hk::common::RobotRoster& roster,
                               hk::common::DdsParticipant& participant)
    : roster_(roster),
      configs_(robot_configs(config, roster)),
      config_(configs_.front()),
      sensor_deadline_s_(config.sensor_deadline()),
      motors_(participant, hk::topics::kMotors, roster.partitions(),
              hk::common::loop_writer_qos(
                  config.mode == LoopMode::kRealtime ? 1.0 / config.rate_hz : 0.01, roster.size())),
      writer_table_(participant.writer_partitions()),
      reader_gate_(config.wait_readers,
                   std::chrono::nanoseconds(participant.reader_settle_time()).count()),
      tick_phase_(hk::common::FixedRateLoop::period_of(config.rate_hz), roster.size()) {
  if (roster.size() > 1) {
    fleet_log_ = std::make_unique<hk::common::DaemonTelemetry>(
        "hk-controller", roster.label(),
        config.mode == LoopMode::kRealtime ? HandoffWait::kNever : HandoffWait::kForRoom,
        roster.size());
  }
  // One checkpoint thread for every robot's file.
  if (!configs_.front().checkpoint.empty()) {
    checkpoints_ = std::make_unique<hk::controller::CheckpointWriter>();
  }
  for (int i = 0; i < roster.size(); ++i) {
    robots_.push_back(std::make_unique<ControllerRobot>(
        configs_[static_cast<std::size_t>(i)], participant,
        [this, i] { return sensors_->counters(i); }, fleet_log_.get(), checkpoints_.get()));
  }
  hk::common::RateLimitedLog* log =
      fleet_log_ ? &fleet_log_->rejections() : &robots_.front()->rejections();
  sensors_ = std::make_unique<SensorReader>(
      participant, hk::topics::kSensors, roster, hk::common::pinned_reader_qos(roster.size()),
      [this](int robot, const hk::SensorFrame& f, char* reason, std::size_t size) {
        const ControllerRobot& r = *robots_[static_cast<std::size_t>(robot)];
        hk::controller::SensorFrameLimits limits;
        limits.sensors = r.latched_sensors();
        limits.motors = r.latched_motors();
        limits.max_abs = config_.max_abs_sensor;
        limits.max_sensors = static_cast<int>(hk::SENSORS_MAX);
        limits.max_motors = static_cast<int>(hk::MOTORS_MAX);
        return hk::controller::check_sensor_frame(f.x().data(), f.x().size(), f.motor_count(),
                                                  limits, reason, size);
      },
      *log, "sensor frame", static_cast<std::int64_t>(std::max(sensor_deadline_s_, 1.0) * 1e9));
  frame_.x().reserve(hk::SENSORS_MAX);
  wait_set_.attach(sensors_->data_condition());
  if (fleet_log_) {
    fleet_log_->start(
        [this](std::int64_t now) {
          for (auto& r : robots_) r->telemetry().serve(now);
        },
        [this](std::int64_t now) {
          for (auto& r : robots_) r->telemetry().serve_second(now);
        });
  } else {
    robots_.front()->start_telemetry();
  }
}

ControllerNode::~ControllerNode() { stop_telemetry(); }

// The shared thread runs every robot's last work; then the robots' last parameter answers have
// one second in all to be acknowledged (not one second each), shared out: each robot may wait
// for its share of what is left, so a reader that never acknowledges one robot's answers (a
// hostile one in its partition) costs that robot's share only.
void ControllerNode::stop_telemetry() {
  if (fleet_log_) fleet_log_->stop();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const auto left = std::max(std::chrono::nanoseconds(0),
                               std::chrono::nanoseconds(end - std::chrono::steady_clock::now()));
    robots_[i]->stop_telemetry(left / static_cast<long>(robots_.size() - i));
  }
}

void ControllerNode::log(LogLevel level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  if (fleet_log_) {
    fleet_log_->vlog(level, format, args);
  } else {
    robots_.front()->telemetry().vlog(level, format, args);
  }
  va_end(args);
}

void ControllerNode::run() {
  std::unique_ptr<hk::common::FixedRateLoop> loop;
  if (config_.mode == LoopMode::kRealtime) {
    loop = std::make_unique<hk::common::FixedRateLoop>(config_.rate_hz);
  }
  run_start_ns_ = hk::common::monotonic_ns();
  for (auto& r : robots_) r->start(run_start_ns_);
  while (!done()) {
    read_and_update(loop.get());
    for (auto& r : robots_) r->take_parameter_requests();
    const std::int64_t now = hk::common::monotonic_ns();
    if (config_.idle_exit_s > 0 && idle(now)) {
      log(LogLevel::kInfo, "no sensor frame for %.1f s%s: exiting (--idle-exit)",
          config_.idle_exit_s, robots() > 1 ? " for any robot" : "");
      break;
    }
    for (auto& r : robots_) {
      r->periodic(loop.get(), now);
      r->end_of_pass();
    }
    if (loop) loop_work_.record(hk::common::monotonic_ns() - woke_ns_);
  }
  if (loop) {
    wakeup_ = loop->stats().wakeup;
    overruns_ = loop->stats().overruns;
  }
  run_s_ = (hk::common::monotonic_ns() - run_start_ns_) * 1e-9;
  for (auto& r : robots_) r->save_checkpoint_now();
  linger();
  stop_telemetry();
}

// Realtime: two loops at one rate on one clock keep the phase they started with. Ticks that fall
// where the plant's frames arrive take some frames a period late and lose the one before (a robot
// answered for 75 % of its frames was measured). TickPhase (tick_phase.hpp) says where to tick
// instead, between the robots' arrival phases, and when to move again.
void ControllerNode::follow_phase(hk::common::FixedRateLoop& loop) {
  std::int64_t anchor = 0;
  if (!tick_phase_.rephase(loop.next_deadline_ns() - loop.period_ns(), anchor)) return;
  loop.rephase(anchor);
  ++rephases_;
}

bool ControllerNode::idle(std::int64_t now) const {
  for (const auto& r : robots_) {
    if (!r->idle_for(config_.idle_exit_s, now)) return false;
  }
  return true;
}

// Read: each robot's newest frame (realtime) or every frame (lockstep); each goes to update().
void ControllerNode::read_and_update(hk::common::FixedRateLoop* loop) {
  if (loop != nullptr) {
    loop->wait_next();
    woke_ns_ = hk::common::monotonic_ns();
    for (int i = 0; i < robots(); ++i) {
      std::int64_t arrived = 0;
      if (!sensors_->take_newest(i, frame_, &arrived)) continue;
      tick_phase_.arrived(i, arrived);
      update(i, frame_);
    }
    follow_phase(*loop);
    return;
  }
  wait_set_.wait_until(next_duty_ns());
  for (int i = 0; i < robots(); ++i) {
    while (sensors_->take_next(i, frame_)) update(i, frame_);
  }
}

std::int64_t ControllerNode::next_duty_ns() const {
  std::int64_t due = robots_.front()->next_duty_ns();
  for (const auto& r : robots_) due = std::min(due, r->next_duty_ns());
  return due;
}

void ControllerNode::update(int robot, const hk::SensorFrame& f) {
  const std::int64_t now = hk::common::monotonic_ns();
  if (!reader_gate_.open(motors_.matched_readers(), now)) {  // --wait-readers
    if (!gate_logged_) {
      log(LogLevel::kInfo, "waiting for %d hk/motors readers before answering (--wait-readers)",
          config_.wait_readers);
      gate_logged_ = true;
    }
    return;
  }
  ControllerRobot& r = *robots_[static_cast<std::size_t>(robot)];
  const ControllerRobot::Answer answer = r.update(f, now);
  if (answer == ControllerRobot::Answer::kNone) return;
  motors_.write(r.answer());
  if (answer == ControllerRobot::Answer::kNew) r.after_answer();
}

// Before the participant goes (DdsParticipant::exit_linger()): a plant that lost the last
// answer and sends its frame again still gets it.
void ControllerNode::linger() {
  const std::int64_t end =
      hk::common::monotonic_ns() +
      std::chrono::nanoseconds(hk::common::DdsParticipant::exit_linger()).count();
  while (hk::common::monotonic_ns() < end && !hk::common::shutdown_requested()) {
    wait_set_.wait_until(end);
    for (int i = 0; i < robots(); ++i) {
      ControllerRobot& r = *robots_[static_cast<std::size_t>(i)];
      while (sensors_->take_next(i, frame_)) {
        if (r.has_answer_to(frame_.seq())) {
          r.count_repeat(frame_.seq(), hk::common::monotonic_ns());
          motors_.write(r.answer());
        }
      }
    }
  }
}

bool ControllerNode::final_checkpoint_failed() const {
  for (const auto& r : robots_) {
    if (r->final_checkpoint_failed()) return true;
  }
  return false;
}

bool ControllerNode::done() const {
  if (hk::common::shutdown_requested()) return true;
  if (config_.steps == 0) return false;
  for (const auto& r : robots_) {
    if (r->answers() < config_.steps) return false;
  }
  return true;
}

nlohmann::json ControllerNode::stats() const {
  nlohmann::json stats;
  if (robots() == 1) {
    stats = robots_.front()->stats();
  } else {
    nlohmann::json each = nlohmann::json::array();
    for (const auto& r : robots_) each.push_back(r->stats());
    // Sums over the robots of the per-robot counts.
    stats = {{"name", roster_.label()}};
    for (const char* key :
         {"steps", "answers", "repeats", "rejected_frames", "rejected_other_wire_version",
          "foreign_frames", "deadline_misses", "learning_resumes", "plant_restarts",
          "waiting_reports", "parameter_requests", "parameter_requests_over_quota",
          "telemetry_dropped"}) {
      std::uint64_t sum = 0;
      for (const auto& e : each) sum += e[key].get<std::uint64_t>();
      stats[key] = sum;
    }
    stats["per_robot"] = each;
  }
  const auto c = sensors_->counters(0);
  stats["robots"] = robots();
  stats["rephases"] = rephases_;  // realtime: the loop moved onto the plant's phase
  if (fleet_log_) stats["fleet_log_lines_dropped"] = fleet_log_->dropped_lines();
  stats["mode"] = hk::common::mode_name(config_.mode);
  stats["rate_hz"] = config_.rate_hz;
  stats["other_robot_frames"] = c.other_robots;
  stats["sibling_frames"] = c.siblings;
  stats["not_granted_frames"] = c.not_granted;
  stats["failed_writes"] = motors_.failed_writes();
  stats.update(hk::common::writer_table_json(writer_table_));
  stats["wall_s"] = run_s_;
  stats["cpu_s"] = hk::common::cpu_seconds();
  stats.update(hk::common::loop_stats_json(wakeup_, loop_work_, overruns_));
  return stats;
}

void ControllerNode::log_summary() const {
  if (robots() <= 8) {
    for (const auto& r : robots_) r->log_summary();
    return;
  }
  std::uint64_t answers = 0;
  for (const auto& r : robots_) answers += r->answers();
  hk::common::log_printf(LogLevel::kInfo, "hk-controller: %s: stopped%s: %llu answers in all",
                         roster_.label().c_str(),
                         hk::common::shutdown_requested() ? " on signal" : "",
                         static_cast<unsigned long long>(answers));
}

}  // namespace hk::node
