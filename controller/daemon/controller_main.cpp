// SPDX-License-Identifier: Apache-2.0
// hk-controller: the homeokinetic controller as a DDS daemon for one robot. Reads hk/sensors,
// answers each frame on hk/motors (seq echoed), publishes hk/state every --state-every steps and
// hk/health every second, takes parameter requests on hk/params and answers each on
// hk/param_status.
//
//   lockstep  every new sensor frame is answered at once; a repeated frame (the plant re-sent it)
//             gets the same answer again, without learning twice
//   realtime  a fixed-rate loop at --rate: each tick answers the newest frame, if it is new
// No sensor frame for --sensor-deadline seconds: learning freezes (the state is kept); when frames
// return, the first one only acts (no learning across the gap). A plant restart (seq going back)
// is handled the same way. Bad frames (wrong n or m, NaN/Inf, |x| > --max-abs-sensor) are rejected
// and counted. The learnt state is checkpointed every --checkpoint-every steps (a snapshot copied
// without allocation, written by a thread of its own) and on SIGINT/SIGTERM; a restart resumes from
// it (C, h, A, b, step, noise generator; the runtime parameters are this run's flags) unless
// --fresh.

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/command_line.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fastdds_log.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/loop_health.hpp"
#include "hk/common/pinned_reader.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/checkpoint_writer.hpp"
#include "hk/controller/frame_session.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/controller/sensor_frame_check.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"
#include "parameter_flags.hpp"
#include "parameter_wire.hpp"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace {

using hk::common::DdsParticipant;
using hk::common::TopicReader;
using hk::common::TopicWriter;
using hk::controller::FrameSession;
using hk::controller::HomeokineticController;

struct Options {
  std::string name = "robot";
  std::string mode = "realtime";
  double rate_hz = 50.0;
  int sensors = 0;
  int motors = 0;
  int domain = 0;
  std::string profile = "default";
  std::string checkpoint;
  std::uint64_t checkpoint_every = 1000;
  bool fresh = false;
  std::uint64_t state_every = 10;
  double sensor_deadline_s = 0.0;  // 0: five periods (realtime) or 1 s (lockstep)
  double max_abs_sensor = 1e6;
  std::uint64_t steps = 0;
  double idle_exit_s = 0.0;
  std::string record_sensors;
  std::string record_motors;
  bool realtime_priority = false;
  std::string stats_json;
  int wait_readers = 0;
};

bool file_exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

void copy_row_major(const Eigen::MatrixXd& M, std::vector<double>& out) {
  out.resize(static_cast<std::size_t>(M.size()));
  std::size_t k = 0;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) out[k++] = M(i, j);
  }
}

class ControllerNode {
 public:
  ControllerNode(const Options& o, const hk::controller::ControllerParams& params,
                 DdsParticipant& participant)
      : o_(o),
        params_(params),
        sensor_deadline_s_(o.sensor_deadline_s > 0 ? o.sensor_deadline_s
                           : o.mode == "realtime"  ? 5.0 / o.rate_hz
                                                   : 1.0),
        reader_settle_ns_(std::chrono::nanoseconds(participant.reader_settle_time()).count()),
        rejections_("hk-controller: " + o.name),
        latched_sensors_(o.sensors),
        latched_motors_(o.motors),
        sensors_(
            participant, hk::topics::kSensors, o.name, hk::common::pinned_reader_qos(),
            [this](const hk::SensorFrame& f, char* reason, std::size_t size) {
              if (f.wire_version() != hk::WIRE_VERSION_CURRENT) {
                std::snprintf(reason, size, "wire_version %u, this controller speaks %u",
                              static_cast<unsigned>(f.wire_version()),
                              static_cast<unsigned>(hk::WIRE_VERSION_CURRENT));
                return false;
              }
              hk::controller::SensorFrameLimits limits;
              limits.sensors = latched_sensors_.load();
              limits.motors = latched_motors_.load();
              limits.max_abs = o_.max_abs_sensor;
              limits.max_sensors = static_cast<int>(hk::SENSORS_MAX);
              limits.max_motors = static_cast<int>(hk::MOTORS_MAX);
              return hk::controller::check_sensor_frame(f.x().data(), f.x().size(), f.motor_count(),
                                                        limits, reason, size);
            },
            rejections_, "sensor frame",
            static_cast<std::int64_t>(std::max(sensor_deadline_s_, 1.0) * 1e9)),
        motors_(participant, hk::topics::kMotors, o.name,
                hk::common::loop_writer_qos(o.mode == "realtime" ? 1.0 / o.rate_hz : 0.01)),
        state_(participant, hk::topics::kState, o.name, hk::common::state_writer_qos()),
        health_(participant, hk::topics::kHealth, o.name, hk::common::state_writer_qos()),
        params_in_(participant, hk::topics::kParams, o.name, hk::common::params_reader_qos()),
        status_(participant, hk::topics::kParamStatus, o.name, hk::common::params_writer_qos()),
        session_(static_cast<std::int64_t>(sensor_deadline_s_ * 1e9)) {
    answer_.robot(o.name);
    answer_.wire_version(hk::WIRE_VERSION_CURRENT);
    state_sample_.robot(o.name);
    state_sample_.wire_version(hk::WIRE_VERSION_CURRENT);
    health_sample_.robot(o.name);
    health_sample_.daemon("controller");
    health_sample_.wire_version(hk::WIRE_VERSION_CURRENT);
    if (!o.checkpoint.empty()) {
      if (const int orphans = hk::common::remove_orphaned_temporaries(o.checkpoint); orphans > 0) {
        log("removed %d temporary file(s) of %s left by a writer that died mid-write", orphans,
            o.checkpoint.c_str());
      }
      writer_ = std::make_unique<hk::controller::CheckpointWriter>(o.checkpoint);
      if (!o.fresh && file_exists(o.checkpoint)) {
        controller_ =
            std::make_unique<HomeokineticController>(hk::controller::load_checkpoint(o.checkpoint));
        controller_->forget_previous_step();
        latched_sensors_ = controller_->sensors();
        latched_motors_ = controller_->motors();
        // The learnt state comes from the checkpoint, the runtime parameters from this run.
        for (const auto& spec : hk::controller::parameter_table()) {
          if (spec.phase == hk::controller::ParameterPhase::kRuntime) {
            controller_->set_parameter(spec.name, spec.get(params_));
          }
        }
        log("resumed from checkpoint %s at step %llu (n = %d, m = %d)", o.checkpoint.c_str(),
            static_cast<unsigned long long>(controller_->state().step), controller_->sensors(),
            controller_->motors());
      }
    }
    if (!o.record_sensors.empty()) sensor_log_ = open_log(o.record_sensors);
    if (!o.record_motors.empty()) motor_log_ = open_log(o.record_motors);
  }

  ~ControllerNode() {
    if (sensor_log_ != nullptr) std::fclose(sensor_log_);
    if (motor_log_ != nullptr) std::fclose(motor_log_);
  }

  void run() {
    std::unique_ptr<hk::common::FixedRateLoop> loop;
    if (o_.mode == "realtime") loop = std::make_unique<hk::common::FixedRateLoop>(o_.rate_hz);
    const std::int64_t run_start = hk::common::monotonic_ns();
    session_.start(run_start);
    std::int64_t last_health_ns = run_start;
    while (!done()) {
      if (loop) {
        loop->wait_next();
        if (sensors_.take_newest(frame_)) handle(frame_);
      } else {
        sensors_.wait(std::chrono::milliseconds(100));
        while (sensors_.take_next(frame_)) handle(frame_);
      }
      handle_parameter_requests();
      const std::int64_t now = hk::common::monotonic_ns();
      if (!session_.seen_frame() && now - last_waiting_log_ns_ >= 10'000'000'000LL) {
        if (last_waiting_log_ns_ != 0) {
          log("still waiting for the plant of robot %s on domain %d: no sensor frame for %.0f s",
              o_.name.c_str(), o_.domain, (now - run_start) * 1e-9);
        }
        last_waiting_log_ns_ = now;
      }
      if (session_.check_deadline(now)) {
        log("no sensor frame for %.3f s: learning frozen, state kept", sensor_deadline_s_);
      }
      if (o_.idle_exit_s > 0 && session_.idle_for(o_.idle_exit_s, now)) {
        log("no sensor frame for %.1f s: exiting (--idle-exit)", o_.idle_exit_s);
        break;
      }
      rejections_.tick(now);
      hk::common::tick_fastdds_log(now);
      if (now - last_health_ns > 1000000000LL) {
        publish_health(loop.get(), (now - last_health_ns) * 1e-9);
        last_health_ns = now;
      }
    }
    if (loop) wakeup_ = loop->stats().wakeup;
    if (loop) overruns_ = loop->stats().overruns;
    run_s_ = (hk::common::monotonic_ns() - run_start) * 1e-9;
    save_checkpoint_now();
    linger();
  }

  void write_stats(const std::string& path) const {
    const nlohmann::json stats = {{"name", o_.name},
                                  {"mode", o_.mode},
                                  {"rate_hz", o_.rate_hz},
                                  {"steps", controller_ ? controller_->state().step : 0},
                                  {"answers", answers_},
                                  {"repeats", session_.repeats()},
                                  {"rejected_frames", rejected()},
                                  {"foreign_frames", sensors_.counters().foreign},
                                  {"plant_writers_followed", sensors_.counters().pin_releases + 1},
                                  {"deadline_misses", session_.deadline_misses()},
                                  {"wall_s", run_s_},
                                  {"loop_ticks", wakeup_.count()},
                                  {"overruns", overruns_},
                                  {"wakeup_p50_us", wakeup_.quantile_us(0.5)},
                                  {"wakeup_p99_us", wakeup_.quantile_us(0.99)},
                                  {"wakeup_max_us", wakeup_.max_ns() / 1000.0},
                                  {"cpu_s", hk::common::cpu_seconds()}};
    hk::common::write_file_atomically(path, stats.dump(2) + "\n");
  }

  void summary() const {
    log("stopped%s: %llu steps, %llu answers, %llu repeats, %llu rejected frames, %llu deadline "
        "misses, %llu parameter requests%s",
        hk::common::shutdown_requested() ? " on signal" : "",
        static_cast<unsigned long long>(controller_ ? controller_->state().step : 0),
        static_cast<unsigned long long>(answers_),
        static_cast<unsigned long long>(session_.repeats()),
        static_cast<unsigned long long>(rejected()),
        static_cast<unsigned long long>(session_.deadline_misses()),
        static_cast<unsigned long long>(requests_seen_),
        o_.checkpoint.empty() ? "" : (", checkpoint " + o_.checkpoint).c_str());
  }

 private:
  template <typename... Args>
  void log(const char* format, Args... args) const {
    std::fprintf(stderr, "hk-controller: %s: ", o_.name.c_str());
    std::fprintf(stderr, format, args...);
    std::fprintf(stderr, "\n");
  }

  static FILE* open_log(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
    return f;
  }

  std::uint64_t rejected() const { return sensors_.counters().invalid; }

  bool done() const {
    return hk::common::shutdown_requested() || (o_.steps > 0 && answers_ >= o_.steps);
  }

  void start_controller(const hk::SensorFrame& f) {
    const int n = o_.sensors > 0 ? o_.sensors : static_cast<int>(f.x().size());
    const int m = o_.motors > 0 ? o_.motors : f.motor_count();
    controller_ = std::make_unique<HomeokineticController>(n, m, params_);
    latched_sensors_ = n;
    latched_motors_ = m;
    log("started: n = %d sensors, m = %d motors (from the first sensor frame)", n, m);
    statuses_.clear();
    requests_.release_held(*controller_, statuses_);
    for (const auto& s : statuses_) publish_status(s);
  }

  void handle(const hk::SensorFrame& f) {
    if (!readers_ready_) {  // --wait-readers: no answer until every expected reader listens
      if (motors_.matched_readers() < o_.wait_readers) {
        if (!waiting_logged_) {
          log("waiting for %d hk/motors readers before answering (--wait-readers)",
              o_.wait_readers);
          waiting_logged_ = true;
        }
        readers_matched_ns_ = 0;
        return;
      }
      // Best-effort answers sent before the readers are ready for them are lost to them.
      const std::int64_t now = hk::common::monotonic_ns();
      if (readers_matched_ns_ == 0) readers_matched_ns_ = now;
      if (o_.wait_readers > 0 && now - readers_matched_ns_ < reader_settle_ns_) return;
      readers_ready_ = true;
    }
    // Admitted frames are valid (PinnedReader's check); one admitted before n and m were latched
    // may still differ from them.
    if (!controller_) start_controller(f);
    if (static_cast<int>(f.x().size()) != controller_->sensors() ||
        f.motor_count() != controller_->motors()) {
      return;
    }
    const std::uint64_t last_seq = session_.last_seq();
    const auto decision = session_.on_frame(f.seq(), hk::common::monotonic_ns());
    if (decision.action == FrameSession::Action::kRepeat) {  // re-sent: same answer, no learning
      motors_.write(answer_);
      return;
    }
    if (decision.event == FrameSession::Event::kPlantRestarted) {
      log("sensor seq went back from %llu to %llu: plant restarted; not learning across it",
          static_cast<unsigned long long>(last_seq), static_cast<unsigned long long>(f.seq()));
    } else if (decision.event == FrameSession::Event::kResumed) {
      log("sensor frames are back: learning resumes");
    }
    if (decision.forget_previous_step) controller_->forget_previous_step();
    statuses_.clear();
    requests_.apply_due(*controller_, statuses_);
    for (const auto& s : statuses_) publish_status(s);

    x_ = Eigen::Map<const Eigen::VectorXd>(f.x().data(), static_cast<Eigen::Index>(f.x().size()));
    y_.resize(controller_->motors());
    controller_->step(x_, y_);
    const std::uint64_t step = controller_->state().step - 1;
    answer_.seq(f.seq());
    answer_.stamp_ns(hk::common::wall_clock_ns());
    answer_.y().assign(y_.data(), y_.data() + y_.size());
    motors_.write(answer_);
    ++answers_;
    session_.answered(f.seq());
    record(step);
    if (o_.state_every > 0 && step % o_.state_every == 0) publish_state(f.seq());
    if (writer_ && o_.checkpoint_every > 0 && (step + 1) % o_.checkpoint_every == 0) {
      writer_->submit(*controller_);
    }
  }

  void record(std::uint64_t step) {
    if (sensor_log_ != nullptr) {
      for (Eigen::Index i = 0; i < x_.size(); ++i) {
        std::fprintf(sensor_log_, i == 0 ? "%.17g" : ",%.17g", x_(i));
      }
      std::fputc('\n', sensor_log_);
    }
    if (motor_log_ != nullptr) {
      if (step == 0 || !motor_header_written_) {
        std::fprintf(motor_log_, "step");
        for (Eigen::Index i = 0; i < y_.size(); ++i)
          std::fprintf(motor_log_, ",y%ld", static_cast<long>(i));
        std::fprintf(motor_log_, ",E\n");
        motor_header_written_ = true;
      }
      std::fprintf(motor_log_, "%llu", static_cast<unsigned long long>(step));
      for (Eigen::Index i = 0; i < y_.size(); ++i) std::fprintf(motor_log_, ",%.17g", y_(i));
      std::fprintf(motor_log_, ",%.17g\n", controller_->last_report().E);
    }
  }

  void publish_state(std::uint64_t seq) {
    const auto& s = controller_->state();
    const auto& r = controller_->last_report();
    state_sample_.step(s.step - 1);
    state_sample_.sensor_seq(seq);
    state_sample_.stamp_ns(hk::common::wall_clock_ns());
    state_sample_.sensors(static_cast<uint16_t>(controller_->sensors()));
    state_sample_.motors(static_cast<uint16_t>(controller_->motors()));
    copy_row_major(s.C, state_sample_.C());
    copy_row_major(s.A, state_sample_.A());
    state_sample_.h().assign(s.h.data(), s.h.data() + s.h.size());
    state_sample_.b().assign(s.b.data(), s.b.data() + s.b.size());
    state_sample_.E(std::isfinite(r.E) ? r.E : -1.0);  // -1: undefined (singular)
    state_sample_.xi_norm(r.xi_norm);
    state_sample_.learn_controller(controller_->params().learn_controller);
    state_sample_.learn_model(controller_->params().learn_model);
    state_sample_.learning_frozen(session_.frozen());
    state_sample_.rejected_frames(rejected());
    state_sample_.singular_steps(r.singular ? 1 : 0);
    state_.write(state_sample_);
  }

  void publish_health(const hk::common::FixedRateLoop* loop, double interval_s) {
    const std::uint64_t steps = controller_ ? controller_->state().step : 0;
    health_sample_.stamp_ns(hk::common::wall_clock_ns());
    health_sample_.steps(steps);
    health_sample_.rate_hz((steps - steps_at_last_health_) / interval_s);
    steps_at_last_health_ = steps;
    health_sample_.deadline_misses(session_.deadline_misses());
    health_sample_.rejected_frames(rejected());
    health_sample_.learning_frozen(session_.frozen() || !controller_ || !session_.seen_frame());
    if (loop != nullptr) hk::common::fill_loop_health(loop->stats(), health_sample_);
    const auto c = sensors_.counters();
    const std::int64_t now = hk::common::monotonic_ns();
    // More than one matched (authorised) writer of this robot's sensor frames: a second plant,
    // whether it sends or not (the plant reports a second controller the same way).
    const int plants = c.matched_writers - 1;
    if (plants > 0) {
      rejections_.event(now, "another plant",
                        "%d other writer(s) of sensor frames for robot %s: a second plant (this "
                        "controller follows one)",
                        plants, o_.name.c_str());
    }
    char note[hk::REASON_MAX + 1];
    if (c.invalid > 0 && now - c.last_invalid_ns < 10'000'000'000LL) {
      std::snprintf(note, sizeof note, "rejecting sensor frames: %.100s", c.last_invalid);
    } else if (c.other_writers > 0 || plants > 0) {
      std::snprintf(note, sizeof note,
                    "%d other writers send frames for this robot (duplicate plants?); following "
                    "%s",
                    std::max(c.other_writers, plants), hk::common::guid_text(c.writer).c_str());
    } else {
      std::snprintf(note, sizeof note, "%s",
                    !controller_ || !session_.seen_frame() ? "waiting for the first sensor frame"
                    : session_.frozen()                    ? "no sensor frames: learning frozen"
                                                           : "running");
    }
    health_sample_.note(note);
    health_.write(health_sample_);
  }

  // At most kRequestsPerPass requests per pass of the loop: a flood of requests (or of list
  // queries, each answered with every parameter) waits in the reader's history for the next
  // passes instead of holding the loop.
  static constexpr int kRequestsPerPass = 16;
  void handle_parameter_requests() {
    for (int taken = 0; taken < kRequestsPerPass && params_in_.take(update_); ++taken) {
      if (update_.robot() != o_.name) continue;
      ++requests_seen_;
      if (update_.action() == hk::PARAM_SET && update_.name() == "reinitialize") {
        reinitialize();
        continue;
      }
      const hk::controller::ParameterRequest r = hk::controller::request_from_wire(update_);
      statuses_.clear();
      requests_.handle(controller_.get(), r, statuses_);
      for (const auto& s : statuses_) publish_status(s);
    }
  }

  // An operator's answer to a plant of other dimensions: the learnt state is dropped and the next
  // valid frame sets n and m (hk-param ROBOT set reinitialize 1). The writer pin is kept: a
  // replaced plant is a new writer, followed once the old one is gone (unmatched, or silent for a
  // second), so a peer that sends this request cannot take the robot over with its own frames.
  void reinitialize() {
    hk::controller::RequestStatus s;
    s.id = update_.request_id();
    s.name = "reinitialize";
    s.value = update_.value();
    if (update_.value() != 1.0) {
      s.result = hk::controller::ParameterOutcome::kOutOfRange;
      s.reason = "reinitialize takes the value 1";
      publish_status(s);
      return;
    }
    log("re-initialising on request %llu: the learnt state (n = %d, m = %d) is dropped; n and m "
        "come from the next sensor frame",
        static_cast<unsigned long long>(s.id), controller_ ? controller_->sensors() : o_.sensors,
        controller_ ? controller_->motors() : o_.motors);
    controller_.reset();
    latched_sensors_ = o_.sensors;
    latched_motors_ = o_.motors;
    session_.reset();
    s.result = hk::controller::ParameterOutcome::kApplied;
    s.reason = "the controller starts afresh from the next sensor frame";
    publish_status(s);
  }

  void publish_status(const hk::controller::RequestStatus& s) {
    hk::ParameterStatus out;
    out.robot(o_.name);
    out.request_id(s.id);
    out.name(s.name.substr(0, hk::PARAM_NAME_MAX));
    out.result(hk::controller::wire_result(s.result));
    out.value(s.value);
    out.min_value(s.min_value);
    out.max_value(s.max_value);
    out.reason(s.reason.substr(0, hk::REASON_MAX));
    out.step(s.step);
    status_.write(out);
    if (s.result != hk::controller::ParameterOutcome::kApplied &&
        s.result != hk::controller::ParameterOutcome::kScheduled && !s.reason.empty() &&
        update_.action() == hk::PARAM_SET) {
      rejections_.event(hk::common::monotonic_ns(), "refused parameter request", "%llu (%s): %s",
                        static_cast<unsigned long long>(s.id),
                        hk::common::log_excerpt(s.name).c_str(),
                        hk::common::log_excerpt(s.reason, 200).c_str());
    }
  }

  // Before the participant goes: half a second in which a plant that lost the last answer and
  // sends its frame again still gets it (and the last samples leave the shared-memory buffers).
  void linger() {
    const std::int64_t end = hk::common::monotonic_ns() + 500000000LL;
    while (hk::common::monotonic_ns() < end && hk::common::shutdown_signal() == 0) {
      sensors_.wait(std::chrono::milliseconds(50));
      while (sensors_.take_next(frame_)) {
        if (session_.has_answer() && frame_.seq() == session_.last_seq()) {
          session_.on_frame(frame_.seq(), hk::common::monotonic_ns());  // counted as a repeat
          motors_.write(answer_);
        }
      }
    }
  }

  // The final checkpoint, written before the participant is torn down (Fast DDS 2.9 may abort at
  // teardown under load; the checkpoint is safe by then).
  void save_checkpoint_now() {
    if (!writer_ || !controller_) return;
    const std::size_t failures = writer_->failures();
    writer_->write_now(*controller_);
    final_checkpoint_failed_ = writer_->failures() != failures;
    if (final_checkpoint_failed_)
      log("the final checkpoint %s could not be written", o_.checkpoint.c_str());
  }

 public:
  bool final_checkpoint_failed() const { return final_checkpoint_failed_; }

 private:
  const Options& o_;
  hk::controller::ControllerParams params_;
  double sensor_deadline_s_;
  std::int64_t reader_settle_ns_;  // DdsParticipant::reader_settle_time()
  hk::common::RateLimitedLog rejections_;
  std::atomic<int> latched_sensors_, latched_motors_;  // 0 until the controller exists
  hk::common::PinnedReader<hk::SensorFrame, hk::SensorFramePubSubType> sensors_;
  TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType> motors_;
  TopicWriter<hk::ControllerState, hk::ControllerStatePubSubType> state_;
  TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType> health_;
  TopicReader<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> params_in_;
  TopicWriter<hk::ParameterStatus, hk::ParameterStatusPubSubType> status_;
  std::unique_ptr<HomeokineticController> controller_;
  std::unique_ptr<hk::controller::CheckpointWriter> writer_;
  hk::controller::ParameterRequests requests_;
  std::vector<hk::controller::RequestStatus> statuses_;
  hk::SensorFrame frame_;
  hk::MotorFrame answer_;
  hk::ControllerState state_sample_;
  hk::DaemonHealth health_sample_;
  hk::ParameterUpdate update_;
  Eigen::VectorXd x_, y_;
  FILE* sensor_log_ = nullptr;
  FILE* motor_log_ = nullptr;
  bool motor_header_written_ = false;
  bool readers_ready_ = false, waiting_logged_ = false;
  std::int64_t readers_matched_ns_ = 0;
  FrameSession session_;
  std::int64_t last_waiting_log_ns_ = 0;
  std::uint64_t answers_ = 0, requests_seen_ = 0;
  bool final_checkpoint_failed_ = false;
  std::uint64_t steps_at_last_health_ = 0;
  hk::common::LatencyHistogram wakeup_;
  std::uint64_t overruns_ = 0;
  double run_s_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "hk-controller: the homeokinetic controller (Der, Hesse, Martius 2006) as a DDS daemon for "
      "robot NAME: answers its hk/sensors frames on hk/motors, learning C, h (Eq. 11) and A, b "
      "(Eq. 12) from \"do nothing / know nothing\".",
      "hk-controller"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  // A flag given twice: the last one counts (an environment file can override a unit's default).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--name", o.name,
                 "robot name: the key of every sample ([A-Za-z0-9_-], 1 to 31 characters)")
      ->check([](const std::string& s) { return hk::common::robot_name_problem(s); })
      ->capture_default_str();
  app.add_option("--mode", o.mode, "realtime (fixed-rate loop) or lockstep (answer every frame)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_option("--rate", o.rate_hz, "realtime: control rate in Hz")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--sensors", o.sensors, "n (0: from the first sensor frame)")
      ->check(CLI::Range(0, static_cast<int>(hk::SENSORS_MAX)));
  app.add_option("--motors", o.motors, "m (0: the plant's motor count in the first frame)")
      ->check(CLI::Range(0, static_cast<int>(hk::MOTORS_MAX)));
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", o.profile, hk::common::kProfileOptionHelp)->capture_default_str();
  app.add_option("--checkpoint", o.checkpoint,
                 "checkpoint file (JSON): resumed from at start unless --fresh, written every "
                 "--checkpoint-every steps and at exit");
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "steps between checkpoints (0: only at exit)")
      ->capture_default_str();
  app.add_flag("--fresh", o.fresh, "ignore an existing checkpoint and start from the parameters");
  app.add_option("--state-every", o.state_every,
                 "publish hk/state every this many steps (0: never)")
      ->capture_default_str();
  app.add_option("--sensor-deadline", o.sensor_deadline_s,
                 "seconds without a sensor frame before learning freezes (0: five periods in "
                 "realtime, 1 s in lockstep)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--max-abs-sensor", o.max_abs_sensor, "frames with a larger |x| are rejected")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--steps", o.steps,
                 "stop after answering this many new frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--idle-exit", o.idle_exit_s,
                 "exit after this many seconds without a sensor frame (0: never)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--record-sensors", o.record_sensors,
                 "write every learnt-from sensor vector as CSV (hk-replay's input format)");
  app.add_option("--record-motors", o.record_motors,
                 "write step,y0..,E per step as CSV (hk-replay's output format)");
  app.add_flag("--realtime-priority", o.realtime_priority,
               "realtime: ask for SCHED_FIFO and locked memory (says whether it got them)");
  app.add_option("--wait-readers", o.wait_readers,
                 "answer no frame until this many hk/motors readers are matched (e.g. 2: the plant "
                 "and a monitor that must see every answer; a lockstep plant re-sends meanwhile)")
      ->check(CLI::Range(0, 64));
  app.add_option("--stats-json", o.stats_json,
                 "write the run's figures (steps, loop wake-up latency, CPU time) as JSON at exit");
  const hk::controller::ParameterFlags parameter_flags(app);
  std::string config_path;
  hk::common::add_config_option(app, config_path);
  if (const int status = hk::common::parse_command_line(app, argc, argv); status >= 0) {
    return status;
  }

  hk::controller::ControllerParams params;
  if (const std::string error = parameter_flags.apply(params); !error.empty()) {
    std::fprintf(stderr, "hk-controller: %s\n", error.c_str());
    return 2;
  }
  hk::common::install_shutdown_handlers();
  try {
    DdsParticipant participant(o.domain, o.profile, "hk-controller/" + o.name, "controller",
                               o.name);
    ControllerNode node(o, params, participant);
    std::fprintf(stderr, "hk-controller: %s: %s mode%s, domain %d, profile %s\n", o.name.c_str(),
                 o.mode.c_str(),
                 o.mode == "realtime" ? (" at " + std::to_string(o.rate_hz) + " Hz").c_str() : "",
                 o.domain, participant.profile_path().c_str());
    if (o.mode == "realtime" && o.realtime_priority) {
      std::fprintf(stderr, "hk-controller: %s: %s\n", o.name.c_str(),
                   hk::common::request_realtime(80, true).message.c_str());
    }
    node.run();
    node.summary();
    if (!o.stats_json.empty()) node.write_stats(o.stats_json);
    if (node.final_checkpoint_failed()) return 1;  // the learnt state of this run is not saved
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-controller: %s\n", e.what());
    return 1;
  }
  return 0;
}
