// SPDX-License-Identifier: Apache-2.0
#include "hk/node/plant_node.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "bounds.h"
#include "hk/common/loop_stats_json.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/reader_gate.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/common/writer_table_json.hpp"

namespace hk::node {

using hk::common::HandoffWait;
using hk::common::LogLevel;
using hk::common::LoopMode;

PlantNode::Robot::Robot(hk::plant::Plant& p, const std::string& n, std::int64_t deadline_ns)
    : plant(p), name(n), watchdog(deadline_ns), x(static_cast<std::size_t>(p.sensors())) {
  frame.robot(n);
  frame.wire_version(hk::WIRE_VERSION_CURRENT);
  frame.motor_count(static_cast<uint16_t>(p.motors()));
  frame.x().resize(x.size());
}

PlantNode::PlantNode(const PlantNodeConfig& config, const hk::common::RobotRoster& roster,
                     std::vector<std::unique_ptr<hk::plant::Plant>>& plants,
                     hk::common::DdsParticipant& participant)
    : config_(config),
      roster_(roster),
      participant_(participant),
      control_period_s_(plants.at(0)->config().step_s * config.control_interval),
      motor_deadline_s_(config.motor_deadline_s > 0 ? config.motor_deadline_s
                                                    : 5 * control_period_s_),
      telemetry_("hk-plant", roster.label(),
                 config.mode == LoopMode::kRealtime ? HandoffWait::kNever : HandoffWait::kForRoom,
                 roster.size()),
      sensors_(participant, hk::topics::kSensors, roster.partitions(),
               hk::common::loop_writer_qos(control_period_s_, roster.size())),
      pose_(participant, hk::topics::kPose, roster.partitions(),
            hk::common::state_writer_qos(roster.size())),
      motors_(
          participant, hk::topics::kMotors, roster, hk::common::pinned_reader_qos(roster.size()),
          [motors = plants.at(0)->motors()](int, const hk::MotorFrame& f, char* reason,
                                            std::size_t size) {
            return hk::plant::check_motors(f.y().data(), f.y().size(), motors, reason, size);
          },
          telemetry_.rejections(), "motor frame",
          static_cast<std::int64_t>(std::max(motor_deadline_s_, 1.0) * 1e9)),
      health_(participant, roster, "plant"),
      health_in_(PlantHealth{std::vector<RobotHealth>(static_cast<std::size_t>(roster.size()))}),
      health_out_{std::vector<RobotHealth>(static_cast<std::size_t>(roster.size()))},
      poses_(kPosesPerRobot * static_cast<std::size_t>(roster.size()), hk::PlantPose{}) {
  if (static_cast<int>(plants.size()) != roster.size()) {
    throw std::invalid_argument("a plant node of " + std::to_string(roster.size()) +
                                " robots given " + std::to_string(plants.size()) + " plants");
  }
  robots_.reserve(plants.size());
  for (int i = 0; i < roster.size(); ++i) {
    robots_.emplace_back(*plants[static_cast<std::size_t>(i)], roster.name(i),
                         static_cast<std::int64_t>(motor_deadline_s_ * 1e9));
  }
  motor_.y().reserve(hk::MOTORS_MAX);
  last_health_ns_ = hk::common::monotonic_ns();
  wait_set_.attach(motors_.data_condition());
  telemetry_.start([this](std::int64_t) { write_poses(); },
                   [this](std::int64_t now) { publish_health(now); });
}

PlantNode::~PlantNode() { telemetry_.stop(); }

bool PlantNode::done() const {
  return hk::common::shutdown_requested() || (config_.frames > 0 && frames_ >= config_.frames);
}

bool PlantNode::wait_for_readers() {
  if (config_.wait_readers <= 0) return true;
  const std::int64_t end =
      hk::common::monotonic_ns() + static_cast<std::int64_t>(config_.wait_readers_timeout_s * 1e9);
  // Best-effort frames sent before the readers are ready for them are lost to them: the gate
  // opens once they have been matched for the settle time. Start-up only: it looks every 10 ms.
  hk::common::ReaderGate gate(config_.wait_readers,
                              std::chrono::nanoseconds(participant_.reader_settle_time()).count());
  while (!gate.open(sensors_.matched_readers(), hk::common::monotonic_ns())) {
    if (hk::common::shutdown_requested() || hk::common::monotonic_ns() > end) {
      hk::common::log_printf(LogLevel::kError,
                             "hk-plant: %s: %d of %d hk/sensors readers matched after %.1f s: "
                             "giving up",
                             roster_.label().c_str(), sensors_.matched_readers(),
                             config_.wait_readers, config_.wait_readers_timeout_s);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  hk::common::log_printf(LogLevel::kInfo, "hk-plant: %s: %d hk/sensors readers matched",
                         roster_.label().c_str(), config_.wait_readers);
  return true;
}

void PlantNode::run() {
  if (config_.mode == LoopMode::kRealtime) {
    run_realtime();
  } else {
    run_lockstep();
  }
  telemetry_.stop();
  std::this_thread::sleep_for(hk::common::DdsParticipant::exit_linger());
}

// The motor deadline of one robot, at one tick.
void PlantNode::watch(Robot& r, bool got_frame, std::int64_t now) {
  const char* who = robots() > 1 ? r.name.c_str() : "";
  const char* sep = robots() > 1 ? ": " : "";
  switch (r.watchdog.on_tick(got_frame, now)) {
    case hk::plant::MotorWatchdog::Event::kFirstFrame:
      r.first_answer_frame = static_cast<std::int64_t>(frames_);
      telemetry_.log(LogLevel::kInfo, "%s%sfirst motor frame at frame %llu", who, sep,
                     static_cast<unsigned long long>(frames_));
      break;
    case hk::plant::MotorWatchdog::Event::kResumed:
      r.resumed_at.record(hk::common::wall_clock_ns());
      telemetry_.log(LogLevel::kInfo, "%s%smotor frames are back at frame %llu; resuming", who, sep,
                     static_cast<unsigned long long>(frames_));
      break;
    case hk::plant::MotorWatchdog::Event::kWentSafe:
      r.plant.set_safe_motors();
      r.safe_at.record(hk::common::wall_clock_ns());
      telemetry_.log(LogLevel::kWarning,
                     "%s%sno motor frame for %.3f s at frame %llu: motors to the safe state (0)",
                     who, sep, motor_deadline_s_, static_cast<unsigned long long>(frames_));
      break;
    case hk::plant::MotorWatchdog::Event::kNone:
      break;
  }
}

void PlantNode::run_realtime() {
  hk::common::FixedRateLoop loop(1.0 / control_period_s_);
  const std::int64_t run_start = hk::common::monotonic_ns();
  std::int64_t last_waiting_log = run_start;
  while (!done()) {
    loop.wait_next();
    const std::int64_t now = hk::common::monotonic_ns();
    int waiting = 0, first_waiting = -1;
    for (int i = 0; i < robots(); ++i) {
      Robot& r = robots_[static_cast<std::size_t>(i)];
      const bool got_frame = take_motors(i, nullptr);
      if (r.first_answer_frame < 0 && !got_frame) {
        if (first_waiting < 0) first_waiting = i;
        ++waiting;
      }
      watch(r, got_frame, now);
      advance(r);
      publish(r);
      post_pose(r);
    }
    ++frames_;
    if (waiting > 0 && now - last_waiting_log >= 10 * hk::common::kNsPerSecond) {
      ++waiting_reports_;
      if (robots() == 1) {
        telemetry_.log(LogLevel::kInfo,
                       "still waiting for the controller of robot %s on domain %d: no motor "
                       "frame for %.0f s",
                       roster_.name(0).c_str(), config_.domain, (now - run_start) * 1e-9);
      } else {
        telemetry_.log(LogLevel::kInfo,
                       "still waiting for the controllers of %d of %d robots (%s first) on "
                       "domain %d: no motor frame for %.0f s",
                       waiting, robots(), roster_.name(first_waiting).c_str(), config_.domain,
                       (now - run_start) * 1e-9);
      }
      last_waiting_log = now;
    }
    post_health(&loop);
    loop_work_.record(hk::common::monotonic_ns() - now);
  }
  wakeup_ = loop.stats().wakeup;
  overruns_ = loop.stats().overruns;
  run_s_ = (hk::common::monotonic_ns() - run_start) * 1e-9;
  telemetry_.log(LogLevel::kInfo, "loop overruns %llu, wake-up latency p99 %.0f us",
                 static_cast<unsigned long long>(loop.stats().overruns),
                 loop.stats().wakeup.quantile_us(0.99));
}

// Every robot still in the run publishes frame k; the robots step once each has its answer to
// k. A robot's unanswered frame goes again every resend_s; a robot without its answer for
// answer_timeout_s leaves the run (the others go on), and the run ends when none is left.
void PlantNode::run_lockstep() {
  const auto resend_ns = static_cast<std::int64_t>(config_.resend_s * 1e9);
  const auto answer_timeout_ns = static_cast<std::int64_t>(config_.answer_timeout_s * 1e9);
  const std::int64_t run_start = hk::common::monotonic_ns();
  while (!done()) {
    const std::int64_t start = hk::common::monotonic_ns();  // round trip: sense, send, answer
    const std::uint64_t waiting_for = frames_;
    int pending = 0;
    for (Robot& r : robots_) {
      if (r.retired) continue;
      r.answered = false;
      publish(r);
      ++pending;
    }
    if (pending == 0) break;
    ++frames_;
    std::int64_t last_report = start, resend_at = start + resend_ns;
    while (pending > 0 && !hk::common::shutdown_requested()) {
      wait_set_.wait_until(resend_at);
      for (int i = 0; i < robots(); ++i) {
        Robot& r = robots_[static_cast<std::size_t>(i)];
        if (r.retired || r.answered) {
          // Late answers, repeats: taken and dropped, so that the reader's condition does not
          // stay triggered and wake this wait at once, again and again.
          while (motors_.take_next(i, motor_)) ++r.dropped_answers;
          continue;
        }
        if (take_motors(i, &waiting_for)) {
          r.answered = true;
          --pending;
        }
      }
      const std::int64_t now = hk::common::monotonic_ns();
      if (pending == 0 || now < resend_at) continue;  // or woken by a stale answer
      const Robot* first_waiting = nullptr;
      for (Robot& r : robots_) {
        if (r.retired || r.answered) continue;
        sensors_.write(r.frame);  // the frame (or its answer) may have been lost: again
        ++resends_;
        if (first_waiting == nullptr) first_waiting = &r;
      }
      resend_at = now + resend_ns;
      if (now - last_report > 5 * hk::common::kNsPerSecond) {
        char which[96] = "";
        if (robots() > 1) {
          std::snprintf(which, sizeof which, " (%d of %d robots, %s first)", pending, robots(),
                        first_waiting->name.c_str());
        }
        telemetry_.log(LogLevel::kInfo, "waiting %.0f s for the motor frame answering %llu%s",
                       (now - start) * 1e-9, static_cast<unsigned long long>(waiting_for), which);
        last_report = now;
      }
      if (answer_timeout_ns > 0 && now - start >= answer_timeout_ns) {
        for (Robot& r : robots_) {
          if (r.retired || r.answered) continue;
          r.retired = true;
          --pending;
          gave_up_ = true;
          telemetry_.log(LogLevel::kError,
                         "no answer to frame %llu from the controller of robot %s on domain %d "
                         "for %.0f s (%d hk/sensors readers matched): giving up "
                         "(--answer-timeout)%s",
                         static_cast<unsigned long long>(waiting_for), r.name.c_str(),
                         config_.domain, (now - start) * 1e-9, sensors_.matched_readers(),
                         robots() > 1 ? "; the other robots go on" : "");
        }
      }
    }
    if (pending > 0) break;  // a signal
    const bool any_answered =
        std::any_of(robots_.begin(), robots_.end(), [](const Robot& r) { return !r.retired; });
    if (!any_answered) break;
    round_trip_.record(hk::common::monotonic_ns() - start);
    for (Robot& r : robots_) {
      if (r.retired) continue;
      post_pose(r);
      advance(r);
    }
    post_health(nullptr);
  }
  run_s_ = (hk::common::monotonic_ns() - run_start) * 1e-9;
}

// Applies the newest valid motor frame of robot `robot` (in lockstep: the one answering
// `*answering`). Returns whether one was applied.
bool PlantNode::take_motors(int robot, const std::uint64_t* answering) {
  // Admitted frames are valid and come from the robot's pinned controller (FleetReader).
  Robot& r = robots_[static_cast<std::size_t>(robot)];
  bool applied = false;
  while (motors_.take_next(robot, motor_)) {
    // Lockstep: a stale answer, or the answer again (the controller repeats it for a frame sent
    // twice), is not a new motor frame.
    if (answering != nullptr && (motor_.seq() != *answering || applied)) continue;
    ++r.motor_frames;
    applied = r.plant.set_motors(motor_.y().data(), motor_.y().size()) ==
                  hk::plant::MotorStatus::kApplied ||
              applied;
  }
  return applied;
}

void PlantNode::advance(Robot& r) {
  for (int i = 0; i < config_.control_interval; ++i) r.plant.step();
}

// Frame k carries seq k.
void PlantNode::publish(Robot& r) {
  r.frame.seq(frames_);
  r.plant.sense(r.x.data());
  r.frame.x().assign(r.x.begin(), r.x.end());
  r.frame.sim_time_s(r.plant.time_s());
  r.frame.stamp_ns(hk::common::wall_clock_ns());
  sensors_.write(r.frame);
}

// Ground truth of the frame just published, handed to the telemetry thread (in lockstep after the
// answer has come, off the sensor-to-motor path). The thread is woken when the queue is half
// full, and in realtime every frame (at the control rate).
void PlantNode::post_pose(const Robot& r) {
  const hk::plant::Pose p = r.plant.pose();
  poses_.push(
      [&](hk::PlantPose& s) {
        s.robot(r.frame.robot());
        s.seq(r.frame.seq());
        s.sim_time_s(r.plant.time_s());
        s.stamp_ns(r.frame.stamp_ns());
        s.position_m(p.position_m);
        s.orientation(p.orientation);
        s.linear_velocity_m_s(p.linear_velocity_m_s);
        s.angular_velocity_rad_s(p.angular_velocity_rad_s);
      },
      telemetry_.wait_policy());
  if (config_.mode == LoopMode::kRealtime || poses_.size() * 2 >= poses_.capacity()) {
    telemetry_.wake();
  }
}

// The telemetry thread: every pose handed over, in order.
void PlantNode::write_poses() {
  while (poses_.pop(pose_out_)) pose_.write(pose_out_);
}

// Once a second the loop hands its figures to the telemetry thread.
void PlantNode::post_health(const hk::common::FixedRateLoop* loop) {
  const std::int64_t now = hk::common::monotonic_ns();
  if (now - last_health_ns_ < hk::common::kNsPerSecond) return;
  last_health_ns_ = now;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    RobotHealth& h = health_out_.robots[i];
    h.figures.steps = frames_;
    h.figures.deadline_misses = robots_[i].watchdog.deadline_misses();
    if (loop != nullptr) h.figures.loop = hk::common::loop_figures(loop->stats());
    h.safe = loop != nullptr && robots_[i].watchdog.safe();
  }
  health_in_.post(health_out_);
}

// hk/health (the telemetry thread, once a second), one sample per robot: frames, rate, loop
// figures, misses, rejected frames, and what the plant is doing with the robot.
void PlantNode::publish_health(std::int64_t now) {
  const PlantHealth* h = health_in_.latest();
  if (h == nullptr) return;
  int most_others = 0;
  for (int i = 0; i < robots(); ++i) {
    const RobotHealth& robot = h->robots[static_cast<std::size_t>(i)];
    const auto c = motors_.counters(i);
    hk::common::FixedText<hk::REASON_MAX + 1> note;
    int others = 0;
    if (!hk::common::describe_loop_reader(c, now, "controller", "motor frames", roster_.name(i),
                                          telemetry_.rejections(), i, note, others)) {
      note = robot.safe ? "no motor frames: motors in the safe state" : "running";
    }
    most_others = std::max(most_others, others);
    hk::common::HealthFigures figures = robot.figures;
    figures.rejected_frames = c.invalid;
    health_.publish(figures, note.view(), now, i);
  }
  if (most_others > most_other_controllers_.load()) most_other_controllers_ = most_others;
}

nlohmann::json PlantNode::stats() const {
  std::uint64_t motor_frames = 0, misses = 0, resumes = 0;
  hk::common::PinnedReaderCounters sum;
  nlohmann::json each = nlohmann::json::array();
  for (int i = 0; i < robots(); ++i) {
    const Robot& r = robots_[static_cast<std::size_t>(i)];
    const auto c = motor_counters(i);
    motor_frames += r.motor_frames;
    misses += r.watchdog.deadline_misses();
    resumes += r.watchdog.resumes();
    sum.invalid += c.invalid;
    sum.other_wire_version += c.other_wire_version;
    sum.foreign += c.foreign;
    each.push_back({{"name", r.name},
                    {"motor_frames", r.motor_frames},
                    {"rejected", c.invalid},
                    {"foreign_frames", c.foreign},
                    {"deadline_misses", r.watchdog.deadline_misses()},
                    {"safe_state_resumes", r.watchdog.resumes()},
                    {"first_answer_frame", r.first_answer_frame},
                    {"retired", r.retired},
                    {"dropped_answers", r.dropped_answers},
                    {"simulated_s", r.plant.time_s()}});
  }
  const Robot& first = robots_[0];
  const auto c0 = motor_counters(0);
  nlohmann::json stats = {{"name", robots() == 1 ? first.name : roster_.label()},
                          {"robots", robots()},
                          {"mode", hk::common::mode_name(config_.mode)},
                          {"frames", frames_},
                          {"motor_frames", motor_frames},
                          {"rejected", sum.invalid},
                          {"rejected_other_wire_version", sum.other_wire_version},
                          {"foreign_frames", sum.foreign},
                          {"other_robot_frames", c0.other_robots},
                          {"sibling_frames", c0.siblings},
                          {"not_granted_frames", c0.not_granted},
                          {"deadline_misses", misses},
                          {"safe_state_resumes", resumes},
                          {"safe_state_wall_s", first.safe_at.seconds()},
                          {"resumed_wall_s", first.resumed_at.seconds()},
                          {"first_answer_frame", first.first_answer_frame},
                          {"waiting_reports", waiting_reports_},
                          {"poses_dropped", poses_.dropped()},
                          {"failed_writes", sensors_.failed_writes() + pose_.failed_writes()},
                          {"other_controllers", most_other_controllers_.load()},
                          {"resends", resends_},
                          {"gave_up_waiting", gave_up_},
                          {"simulated_s", first.plant.time_s()},
                          {"wall_s", run_s_},
                          {"frames_per_s", run_s_ > 0 ? frames_ / run_s_ : 0.0},
                          {"round_trip_p50_us", round_trip_.quantile_us(0.5)},
                          {"round_trip_p99_us", round_trip_.quantile_us(0.99)},
                          {"cpu_s", hk::common::cpu_seconds()}};
  if (robots() > 1) stats["per_robot"] = each;
  stats.update(hk::common::loop_stats_json(wakeup_, loop_work_, overruns_));
  stats.update(hk::common::writer_table_json(participant_.writer_partitions()));
  return stats;
}

void PlantNode::log_summary() const {
  std::uint64_t motor_frames = 0, rejected = 0, misses = 0;
  for (int i = 0; i < robots(); ++i) {
    motor_frames += robots_[static_cast<std::size_t>(i)].motor_frames;
    rejected += motor_counters(i).invalid;
    misses += robots_[static_cast<std::size_t>(i)].watchdog.deadline_misses();
  }
  hk::common::log_printf(
      LogLevel::kInfo,
      "hk-plant: %s: stopped%s: %llu frames, %llu motor frames, %llu rejected, %llu deadline "
      "misses, %llu resends, %.2f s simulated",
      roster_.label().c_str(), hk::common::shutdown_requested() ? " on signal" : "",
      static_cast<unsigned long long>(frames_), static_cast<unsigned long long>(motor_frames),
      static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(misses),
      static_cast<unsigned long long>(resends_), robots_[0].plant.time_s());
}

}  // namespace hk::node
