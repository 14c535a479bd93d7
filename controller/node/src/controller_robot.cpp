// SPDX-License-Identifier: Apache-2.0
#include "hk/node/controller_robot.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/controller/checkpoint.hpp"

namespace hk::node {

using hk::common::LogLevel;
using hk::controller::FrameSession;
using hk::controller::HomeokineticController;

namespace {
// A flood of requests waits for the next passes: 4 a pass held the secure victim at 49.3 Hz of
// 50.3 under the hostile suite's 4000 requests, 16 a pass at 46.3 to 48.3.
constexpr int kRequestsPerPass = 4;
}  // namespace

ControllerRobot::ControllerRobot(const ControllerNodeConfig& config,
                                 hk::common::DdsParticipant& participant,
                                 std::function<hk::common::PinnedReaderCounters()> counters,
                                 hk::common::DaemonTelemetry* shared_thread,
                                 hk::controller::CheckpointWriter* checkpoints)
    : config_(config),
      sensor_deadline_s_(config.sensor_deadline()),
      latched_sensors_(config.sensors),
      latched_motors_(config.motors),
      counters_(std::move(counters)),
      telemetry_(config, participant, shared_thread),
      session_(static_cast<std::int64_t>(sensor_deadline_s_ * 1e9)) {
  answer_.robot(config.name);
  answer_.wire_version(hk::WIRE_VERSION_CURRENT);
  answer_.y().reserve(hk::MOTORS_MAX);
  statuses_.reserve(hk::controller::ParameterRequests::kMaxStatusesPerCall);
  request_.values.reserve(hk::MATRIX_MAX);
  if (!config.checkpoint.empty()) {
    if (checkpoints == nullptr)
      throw std::logic_error("a checkpoint file needs a checkpoint thread");
    checkpoints_ = checkpoints;
    resume_from_checkpoint();
  }
  telemetry_.watch(counters_);
}

ControllerRobot::~ControllerRobot() { telemetry_.stop(); }

void ControllerRobot::resume_from_checkpoint() {
  if (const int orphans = hk::common::remove_orphaned_temporaries(config_.checkpoint);
      orphans > 0) {
    orphans_removed_ = orphans;
    hk::common::log_printf(LogLevel::kWarning,
                           "hk-controller: %s: removed %d temporary file(s) of %s left by a "
                           "writer that died mid-write",
                           config_.name.c_str(), orphans, config_.checkpoint.c_str());
  }
  checkpoint_slot_ = checkpoints_->add(config_.checkpoint);
  if (config_.fresh || !std::filesystem::exists(config_.checkpoint)) return;
  // A checkpoint that cannot be read stops the start, for a fleet too: the robot's learnt state is
  // never dropped without the operator's word.
  try {
    controller_ = std::make_unique<HomeokineticController>(
        hk::controller::load_checkpoint(config_.checkpoint));
  } catch (const std::exception& e) {
    throw std::runtime_error("robot " + config_.name + ": " + e.what() +
                             " (kept as it is: move it away to start this robot afresh; --fresh "
                             "starts every robot afresh)");
  }
  controller_->forget_previous_step();
  resumed_from_step_ = static_cast<std::int64_t>(controller_->state().step);
  latched_sensors_ = controller_->sensors();
  latched_motors_ = controller_->motors();
  // The learnt state comes from the checkpoint, the runtime parameters from this run.
  for (const auto& spec : hk::controller::parameter_table()) {
    if (spec.phase == hk::controller::ParameterPhase::kRuntime) {
      controller_->set_parameter(spec.name, spec.get(config_.params));
    }
  }
  prepare_for(controller_->sensors(), controller_->motors());
  hk::common::log_printf(LogLevel::kInfo,
                         "hk-controller: %s: resumed from checkpoint %s at step %llu (n = %d, "
                         "m = %d)",
                         config_.name.c_str(), config_.checkpoint.c_str(),
                         static_cast<unsigned long long>(controller_->state().step),
                         controller_->sensors(), controller_->motors());
}

// The next health sample, the sensor deadline, the "still waiting" line or the idle exit.
std::int64_t ControllerRobot::next_duty_ns() const {
  std::int64_t due =
      std::min(last_health_ns_ + hk::common::kNsPerSecond, session_.next_deadline_ns());
  if (!session_.seen_frame())
    due = std::min(due, last_waiting_log_ns_ + 10 * hk::common::kNsPerSecond);
  if (config_.idle_exit_s > 0) {
    due = std::min(
        due, session_.last_frame_ns() + static_cast<std::int64_t>(config_.idle_exit_s * 1e9) + 1);
  }
  return due;
}

ControllerRobot::Answer ControllerRobot::update(const hk::SensorFrame& f, std::int64_t now) {
  // Admitted frames are valid (the reader's check); one admitted before n and m were latched
  // may still differ from them.
  if (!controller_) start_controller(f);
  if (static_cast<int>(f.x().size()) != controller_->sensors() ||
      f.motor_count() != controller_->motors()) {
    return Answer::kNone;
  }
  const std::uint64_t last_seq = session_.last_seq();
  const auto decision = session_.on_frame(f.seq(), now);
  if (decision.action == FrameSession::Action::kRepeat) {  // re-sent: same answer, no learning
    return Answer::kRepeat;
  }
  if (decision.event == FrameSession::Event::kPlantRestarted) {
    ++plant_restarts_;
    telemetry_.rejections().event(
        now, "plant restarted", "sensor seq went back from %llu to %llu; not learning across it",
        static_cast<unsigned long long>(last_seq), static_cast<unsigned long long>(f.seq()));
  } else if (decision.event == FrameSession::Event::kResumed) {
    ++resumes_;
    resumed_at_.record(hk::common::wall_clock_ns());
    telemetry_.log(LogLevel::kInfo, "sensor frames are back: learning resumes");
  }
  if (decision.forget_previous_step) controller_->forget_previous_step();
  statuses_.clear();
  requests_.apply_due(*controller_, statuses_);
  telemetry_.post_statuses(statuses_, hk::controller::ParameterAction::kSet);

  x_ = Eigen::Map<const Eigen::VectorXd>(f.x().data(), static_cast<Eigen::Index>(f.x().size()));
  controller_->step(x_, y_);
  const std::uint64_t step = controller_->state().step - 1;
  answer_.seq(f.seq());
  answer_.stamp_ns(hk::common::wall_clock_ns());
  answer_.y().assign(y_.data(), y_.data() + y_.size());
  ++answers_;
  session_.answered(f.seq());
  answered_step_ = step;
  return Answer::kNew;
}

// After the answer is written: records, state, checkpoint (off the sensor-to-motor path).
void ControllerRobot::after_answer() {
  const std::uint64_t step = answered_step_;
  telemetry_.post_record(step, x_, y_, controller_->last_report().E);
  if (config_.state_every > 0 && step % config_.state_every == 0) {
    telemetry_.post_state(*controller_, answer_.seq(), session_.frozen(), counters_().invalid);
  }
  if (checkpoints_ && config_.checkpoint_every > 0 && (step + 1) % config_.checkpoint_every == 0) {
    checkpoints_->submit(*controller_, checkpoint_slot_);
  }
  if (step_observer_) step_observer_(step);
}

// Warm-up: the controller, its vectors and every slot that depends on n and m are made here.
void ControllerRobot::start_controller(const hk::SensorFrame& f) {
  const int n = config_.sensors > 0 ? config_.sensors : static_cast<int>(f.x().size());
  const int m = config_.motors > 0 ? config_.motors : f.motor_count();
  controller_ = std::make_unique<HomeokineticController>(n, m, config_.params);
  latched_sensors_ = n;
  latched_motors_ = m;
  prepare_for(n, m);
  if (checkpoints_) checkpoints_->reserve(*controller_, checkpoint_slot_);
  telemetry_.log(LogLevel::kInfo,
                 "started: n = %d sensors, m = %d motors (from the first sensor frame)", n, m);
  statuses_.clear();
  requests_.release_held(*controller_, statuses_);
  telemetry_.post_statuses(statuses_, hk::controller::ParameterAction::kSet);
}

void ControllerRobot::prepare_for(int n, int m) {
  x_.resize(n);
  y_.resize(m);
  requests_.reserve_values(static_cast<std::size_t>(n * m));
  telemetry_.shape(n, m);
}

void ControllerRobot::take_parameter_requests() {
  for (int taken = 0; taken < kRequestsPerPass && telemetry_.take_request(request_); ++taken) {
    statuses_.clear();
    const bool reinitialize = requests_.handle(controller_.get(), request_, statuses_);
    telemetry_.post_statuses(statuses_, request_.action);
    if (!reinitialize) continue;
    // An operator's answer to a plant of other dimensions: the learnt state is dropped and the
    // next valid frame sets n and m. The writer pin is kept: a replaced plant is a new writer,
    // followed once the old one is gone, so a peer that sends this request cannot take the
    // robot over with its own frames.
    telemetry_.rejections().event(
        hk::common::monotonic_ns(), "re-initialised on request",
        "request %llu: the learnt state (n = %d, m = %d) and the pending requests are dropped; n "
        "and m come from the next sensor frame",
        static_cast<unsigned long long>(request_.id),
        controller_ ? controller_->sensors() : config_.sensors,
        controller_ ? controller_->motors() : config_.motors);
    controller_.reset();
    latched_sensors_ = config_.sensors;
    latched_motors_ = config_.motors;
    session_.reset();
  }
}

void ControllerRobot::periodic(const hk::common::FixedRateLoop* loop, std::int64_t now) {
  if (!session_.seen_frame() && now - last_waiting_log_ns_ >= 10 * hk::common::kNsPerSecond) {
    if (last_waiting_log_ns_ != 0) {
      ++waiting_reports_;
      telemetry_.log(LogLevel::kInfo,
                     "still waiting for the plant of robot %s on domain %d: no sensor "
                     "frame for %.0f s",
                     config_.name.c_str(), config_.domain, (now - run_start_ns_) * 1e-9);
    }
    last_waiting_log_ns_ = now;
  }
  if (session_.check_deadline(now)) {
    frozen_at_.record(hk::common::wall_clock_ns());
    telemetry_.log(LogLevel::kWarning, "no sensor frame for %.3f s: learning frozen, state kept",
                   sensor_deadline_s_);
  }
  if (now - last_health_ns_ < hk::common::kNsPerSecond) return;
  last_health_ns_ = now;
  ControllerHealth h;
  h.figures.steps = controller_ ? controller_->state().step : 0;
  h.figures.deadline_misses = session_.deadline_misses();
  if (loop != nullptr) h.figures.loop = hk::common::loop_figures(loop->stats());
  h.started = controller_ != nullptr;
  h.seen_frame = session_.seen_frame();
  h.frozen = session_.frozen();
  telemetry_.post_health(h);
}

// The final checkpoint, written before the participant is torn down (Fast DDS 2.9 may abort at
// teardown under load; the checkpoint is safe by then).
void ControllerRobot::save_checkpoint_now() {
  if (!checkpoints_ || !controller_) return;
  const std::size_t failures = checkpoints_->failures(checkpoint_slot_);
  checkpoints_->write_now(*controller_, checkpoint_slot_);
  final_checkpoint_failed_ = checkpoints_->failures(checkpoint_slot_) != failures;
  if (final_checkpoint_failed_) {
    hk::common::log_printf(LogLevel::kError,
                           "hk-controller: %s: the final checkpoint %s could not be written",
                           config_.name.c_str(), config_.checkpoint.c_str());
  }
}

nlohmann::json ControllerRobot::stats() const {
  const auto c = counters_();
  return {{"name", config_.name},
          {"steps", controller_ ? controller_->state().step : 0},
          {"answers", answers_},
          {"repeats", session_.repeats()},
          {"rejected_frames", c.invalid},
          {"rejected_other_wire_version", c.other_wire_version},
          {"foreign_frames", c.foreign},
          {"plant_writers_followed", c.pin_releases + 1},
          {"deadline_misses", session_.deadline_misses()},
          {"learning_resumes", resumes_},
          {"frozen_wall_s", frozen_at_.seconds()},
          {"resumed_wall_s", resumed_at_.seconds()},
          {"plant_restarts", plant_restarts_},
          {"other_plants", telemetry_.most_other_plants()},
          {"resumed_from_step", resumed_from_step_},
          {"orphaned_temporaries_removed", orphans_removed_},
          {"waiting_reports", waiting_reports_},
          {"final_checkpoint", !checkpoints_ || !controller_ ? "none"
                               : final_checkpoint_failed_    ? "failed"
                                                             : "written"},
          {"parameter_requests", telemetry_.requests_seen()},
          {"parameter_requests_over_quota", telemetry_.requests_over_quota()},
          {"telemetry_dropped", telemetry_.dropped()}};
}

void ControllerRobot::log_summary() const {
  hk::common::log_printf(
      LogLevel::kInfo,
      "hk-controller: %s: stopped%s: %llu steps, %llu answers, %llu repeats, %llu rejected "
      "frames, %llu deadline misses, %llu parameter requests%s%s",
      config_.name.c_str(), hk::common::shutdown_requested() ? " on signal" : "",
      static_cast<unsigned long long>(controller_ ? controller_->state().step : 0),
      static_cast<unsigned long long>(answers_),
      static_cast<unsigned long long>(session_.repeats()),
      static_cast<unsigned long long>(counters_().invalid),
      static_cast<unsigned long long>(session_.deadline_misses()),
      static_cast<unsigned long long>(telemetry_.requests_seen()),
      config_.checkpoint.empty() ? "" : ", checkpoint ", config_.checkpoint.c_str());
}

}  // namespace hk::node
