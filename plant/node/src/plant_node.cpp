// SPDX-License-Identifier: Apache-2.0
#include "hk/node/plant_node.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "bounds.h"
#include "hk/common/loop_stats_json.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/reader_gate.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"

namespace hk::node {

using hk::common::HandoffWait;
using hk::common::LogLevel;
using hk::common::LoopMode;

namespace {
constexpr std::int64_t kSecondNs = 1'000'000'000;
}  // namespace

PlantNode::PlantNode(const PlantNodeConfig& config, hk::plant::Plant& plant,
                     hk::common::DdsParticipant& participant)
    : config_(config),
      plant_(plant),
      participant_(participant),
      control_period_s_(plant.config().step_s * config.control_interval),
      motor_deadline_s_(config.motor_deadline_s > 0 ? config.motor_deadline_s
                                                    : 5 * control_period_s_),
      telemetry_("hk-plant", config.name,
                 config.mode == LoopMode::kRealtime ? HandoffWait::kNever : HandoffWait::kForRoom),
      sensors_(participant, hk::topics::kSensors, config.name,
               hk::common::loop_writer_qos(control_period_s_)),
      pose_(participant, hk::topics::kPose, config.name, hk::common::state_writer_qos()),
      motors_(
          participant, hk::topics::kMotors, config.name, hk::common::pinned_reader_qos(),
          [this](const hk::MotorFrame& f, char* reason, std::size_t size) {
            return hk::plant::check_motors(f.y().data(), f.y().size(), plant_.motors(), reason,
                                           size);
          },
          telemetry_.rejections(), "motor frame",
          static_cast<std::int64_t>(std::max(motor_deadline_s_, 1.0) * 1e9)),
      health_(participant, config.name, "plant"),
      watchdog_(static_cast<std::int64_t>(motor_deadline_s_ * 1e9)),
      poses_(kPoses,
             [&config] {
               hk::PlantPose p;
               p.robot(config.name);
               return p;
             }()),
      x_(static_cast<std::size_t>(plant.sensors())) {
  frame_.robot(config.name);
  frame_.wire_version(hk::WIRE_VERSION_CURRENT);
  frame_.motor_count(static_cast<uint16_t>(plant.motors()));
  frame_.x().resize(x_.size());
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
                             config_.name.c_str(), sensors_.matched_readers(), config_.wait_readers,
                             config_.wait_readers_timeout_s);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  hk::common::log_printf(LogLevel::kInfo, "hk-plant: %s: %d hk/sensors readers matched",
                         config_.name.c_str(), config_.wait_readers);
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

void PlantNode::run_realtime() {
  hk::common::FixedRateLoop loop(1.0 / control_period_s_);
  const std::int64_t run_start = hk::common::monotonic_ns();
  std::int64_t last_waiting_log = run_start;
  while (!done()) {
    loop.wait_next();
    const std::int64_t now = hk::common::monotonic_ns();
    const bool got_frame = take_motors(nullptr);
    if (first_answer_frame_ < 0 && !got_frame && now - last_waiting_log >= 10 * kSecondNs) {
      ++waiting_reports_;
      telemetry_.log(LogLevel::kInfo,
                     "still waiting for the controller of robot %s on domain %d: no motor frame "
                     "for %.0f s",
                     config_.name.c_str(), config_.domain, (now - run_start) * 1e-9);
      last_waiting_log = now;
    }
    switch (watchdog_.on_tick(got_frame, now)) {
      case hk::plant::MotorWatchdog::Event::kFirstFrame:
        first_answer_frame_ = static_cast<std::int64_t>(frames_);
        telemetry_.log(LogLevel::kInfo, "first motor frame at frame %llu",
                       static_cast<unsigned long long>(frames_));
        break;
      case hk::plant::MotorWatchdog::Event::kResumed:
        resumed_at_.record(hk::common::wall_clock_ns());
        telemetry_.log(LogLevel::kInfo, "motor frames are back at frame %llu; resuming",
                       static_cast<unsigned long long>(frames_));
        break;
      case hk::plant::MotorWatchdog::Event::kWentSafe:
        plant_.set_safe_motors();
        safe_at_.record(hk::common::wall_clock_ns());
        telemetry_.log(LogLevel::kWarning,
                       "no motor frame for %.3f s at frame %llu: motors to the safe state (0)",
                       motor_deadline_s_, static_cast<unsigned long long>(frames_));
        break;
      case hk::plant::MotorWatchdog::Event::kNone:
        break;
    }
    advance();
    publish();
    post_pose();
    post_health(&loop, watchdog_.safe());
    loop_work_.record(hk::common::monotonic_ns() - now);
  }
  wakeup_ = loop.stats().wakeup;
  overruns_ = loop.stats().overruns;
  run_s_ = (hk::common::monotonic_ns() - run_start) * 1e-9;
  telemetry_.log(LogLevel::kInfo, "loop overruns %llu, wake-up latency p99 %.0f us",
                 static_cast<unsigned long long>(loop.stats().overruns),
                 loop.stats().wakeup.quantile_us(0.99));
}

void PlantNode::run_lockstep() {
  const auto resend_ns = static_cast<std::int64_t>(config_.resend_s * 1e9);
  const auto answer_timeout_ns = static_cast<std::int64_t>(config_.answer_timeout_s * 1e9);
  const std::int64_t run_start = hk::common::monotonic_ns();
  while (!done()) {
    const std::int64_t start = hk::common::monotonic_ns();  // round trip: sense, send, answer
    publish();
    const std::uint64_t waiting_for = frame_.seq();
    std::int64_t last_report = start, resend_at = start + resend_ns;
    bool answered = false;
    while (!answered && !hk::common::shutdown_requested()) {
      wait_set_.wait_until(resend_at);
      answered = take_motors(&waiting_for);
      const std::int64_t now = hk::common::monotonic_ns();
      if (answered || now < resend_at) continue;  // or woken by a stale answer
      sensors_.write(frame_);  // the frame (or its answer) may have been lost: send it again
      ++resends_;
      resend_at = now + resend_ns;
      if (now - last_report > 5 * kSecondNs) {
        telemetry_.log(LogLevel::kInfo, "waiting %.0f s for the motor frame answering %llu",
                       (now - start) * 1e-9, static_cast<unsigned long long>(waiting_for));
        last_report = now;
      }
      if (answer_timeout_ns > 0 && now - start >= answer_timeout_ns) {
        gave_up_ = true;
        telemetry_.log(LogLevel::kError,
                       "no answer to frame %llu from the controller of robot %s on domain %d for "
                       "%.0f s (%d hk/sensors readers matched): giving up (--answer-timeout)",
                       static_cast<unsigned long long>(waiting_for), config_.name.c_str(),
                       config_.domain, (now - start) * 1e-9, sensors_.matched_readers());
        break;
      }
    }
    if (!answered) break;
    round_trip_.record(hk::common::monotonic_ns() - start);
    post_pose();
    advance();
    post_health(nullptr, false);
  }
  run_s_ = (hk::common::monotonic_ns() - run_start) * 1e-9;
}

// Applies the newest valid motor frame for this robot (in lockstep: the one answering
// `*answering`). Returns whether one was applied.
bool PlantNode::take_motors(const std::uint64_t* answering) {
  // Admitted frames are valid and come from the pinned controller (PinnedReader).
  bool applied = false;
  while (motors_.take_next(motor_)) {
    // Lockstep: a stale answer, or the answer again (the controller repeats it for a frame sent
    // twice), is not a new motor frame.
    if (answering != nullptr && (motor_.seq() != *answering || applied)) continue;
    ++motor_frames_;
    applied = plant_.set_motors(motor_.y().data(), motor_.y().size()) ==
                  hk::plant::MotorStatus::kApplied ||
              applied;
  }
  return applied;
}

void PlantNode::advance() {
  for (int i = 0; i < config_.control_interval; ++i) plant_.step();
}

// Frame k carries seq k.
void PlantNode::publish() {
  frame_.seq(frames_);
  plant_.sense(x_.data());
  frame_.x().assign(x_.begin(), x_.end());
  frame_.sim_time_s(plant_.time_s());
  frame_.stamp_ns(hk::common::wall_clock_ns());
  sensors_.write(frame_);
  ++frames_;
}

// Ground truth of the frame just published, handed to the telemetry thread (in lockstep after the
// answer has come, off the sensor-to-motor path). The thread is woken when the queue is half
// full, and in realtime every frame (at the control rate).
void PlantNode::post_pose() {
  const hk::plant::Pose p = plant_.pose();
  poses_.push(
      [&](hk::PlantPose& s) {
        s.seq(frame_.seq());
        s.sim_time_s(plant_.time_s());
        s.stamp_ns(frame_.stamp_ns());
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
void PlantNode::post_health(const hk::common::FixedRateLoop* loop, bool safe) {
  const std::int64_t now = hk::common::monotonic_ns();
  if (now - last_health_ns_ < kSecondNs) return;
  last_health_ns_ = now;
  PlantHealth h;
  h.figures.steps = frames_;
  h.figures.deadline_misses = watchdog_.deadline_misses();
  if (loop != nullptr) h.figures.loop = hk::common::loop_figures(loop->stats());
  h.safe = safe;
  health_in_.post(h);
}

// hk/health (the telemetry thread, once a second): frames, rate, loop figures, misses, rejected
// frames, and what the plant is doing.
void PlantNode::publish_health(std::int64_t now) {
  const PlantHealth* h = health_in_.latest();
  if (h == nullptr) return;
  const auto c = motors_.counters();
  hk::common::FixedText<hk::REASON_MAX + 1> note;
  int others = 0;
  if (!hk::common::describe_loop_reader(c, now, "controller", "motor frames", config_.name,
                                        telemetry_.rejections(), note, others)) {
    note = h->safe ? "no motor frames: motors in the safe state" : "running";
  }
  if (others > most_other_controllers_.load()) most_other_controllers_ = others;
  hk::common::HealthFigures figures = h->figures;
  figures.rejected_frames = c.invalid;
  health_.publish(figures, note.view(), now);
}

nlohmann::json PlantNode::stats() const {
  nlohmann::json stats = {{"name", config_.name},
                          {"mode", hk::common::mode_name(config_.mode)},
                          {"frames", frames_},
                          {"motor_frames", motor_frames_},
                          {"rejected", motors_.counters().invalid},
                          {"rejected_other_wire_version", motors_.counters().other_wire_version},
                          {"foreign_frames", motors_.counters().foreign},
                          {"deadline_misses", watchdog_.deadline_misses()},
                          {"safe_state_resumes", watchdog_.resumes()},
                          {"safe_state_wall_s", safe_at_.seconds()},
                          {"resumed_wall_s", resumed_at_.seconds()},
                          {"first_answer_frame", first_answer_frame_},
                          {"waiting_reports", waiting_reports_},
                          {"poses_dropped", poses_.dropped()},
                          {"other_controllers", most_other_controllers_.load()},
                          {"resends", resends_},
                          {"gave_up_waiting", gave_up_},
                          {"simulated_s", plant_.time_s()},
                          {"wall_s", run_s_},
                          {"frames_per_s", run_s_ > 0 ? frames_ / run_s_ : 0.0},
                          {"round_trip_p50_us", round_trip_.quantile_us(0.5)},
                          {"round_trip_p99_us", round_trip_.quantile_us(0.99)},
                          {"cpu_s", hk::common::cpu_seconds()}};
  stats.update(hk::common::loop_stats_json(wakeup_, loop_work_, overruns_));
  return stats;
}

void PlantNode::log_summary() const {
  hk::common::log_printf(
      LogLevel::kInfo,
      "hk-plant: %s: stopped%s: %llu frames, %llu motor frames, %llu rejected, %llu deadline "
      "misses, %llu resends, %.2f s simulated",
      config_.name.c_str(), hk::common::shutdown_requested() ? " on signal" : "",
      static_cast<unsigned long long>(frames_), static_cast<unsigned long long>(motor_frames_),
      static_cast<unsigned long long>(motors_.counters().invalid),
      static_cast<unsigned long long>(watchdog_.deadline_misses()),
      static_cast<unsigned long long>(resends_), plant_.time_s());
}

}  // namespace hk::node
