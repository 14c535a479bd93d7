// SPDX-License-Identifier: Apache-2.0
#include "hk/node/controller_telemetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <stdexcept>

#include "bounds.h"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/controller/motor_log.hpp"
#include "hk/controller/sensor_log.hpp"
#include "hk/node/parameter_wire.hpp"

namespace hk::node {

using hk::common::HandoffWait;
using hk::controller::ParameterOutcome;

namespace {
HandoffWait wait_for(hk::common::LoopMode mode) {
  return mode == hk::common::LoopMode::kRealtime ? HandoffWait::kNever : HandoffWait::kForRoom;
}
}  // namespace

ControllerTelemetry::ControllerTelemetry(const ControllerNodeConfig& config,
                                         hk::common::DdsParticipant& participant,
                                         hk::common::DaemonTelemetry* shared)
    : config_(config),
      wait_(wait_for(config.mode)),
      own_thread_(shared != nullptr ? nullptr
                                    : std::make_unique<hk::common::DaemonTelemetry>(
                                          "hk-controller", config.name, wait_)),
      thread_(shared != nullptr ? *shared : *own_thread_),
      prefix_("hk-controller: " + config.name + ": "),
      rejections_("hk-controller: " + config.name, {}, &hk::common::DaemonTelemetry::queue_sink,
                  &thread_),
      state_writer_(participant, hk::topics::kState, config.name, hk::common::state_writer_qos()),
      status_writer_(participant, hk::topics::kParamStatus, config.name,
                     hk::common::params_writer_qos()),
      params_reader_(participant, hk::topics::kParams, config.name,
                     hk::common::params_reader_qos()),
      health_(participant, config.name, "controller"),
      states_(kStates),
      statuses_(kStatuses),
      records_(config.record_sensors.empty() && config.record_motors.empty() ? 1 : kRecords),
      requests_(kRequests) {
  if (!config.record_sensors.empty()) sensor_log_ = open_record(config.record_sensors);
  if (!config.record_motors.empty()) motor_log_ = open_record(config.record_motors);
  request_in_.values.reserve(hk::MATRIX_MAX);
  requests_.reshape([](hk::controller::ParameterRequest& r) { r.values.reserve(hk::MATRIX_MAX); });
  thread_.attach(params_reader_.data_condition());
}

ControllerTelemetry::~ControllerTelemetry() {
  stop();
  // The reader goes before the thread's wait set (members in reverse order): detach it first.
  if (!params_paused_ && quota_pause_until_ns_ == 0) {
    thread_.detach(params_reader_.data_condition());
  }
  if (sensor_log_ != nullptr) std::fclose(sensor_log_);
  if (motor_log_ != nullptr) std::fclose(motor_log_);
}

std::FILE* ControllerTelemetry::open_record(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  return f;
}

void ControllerTelemetry::start() {
  if (!own_thread_) return;
  own_thread_->start([this](std::int64_t now) { work(now); },
                     [this](std::int64_t now) { each_second(now); });
}

void ControllerTelemetry::stop(std::chrono::nanoseconds acknowledgments) {
  if (own_thread_) own_thread_->stop();
  // The last parameter answers reach the operators matched now before the participant goes.
  if (!stopped_) status_writer_.wait_for_acknowledgments(acknowledgments);
  stopped_ = true;
  states_.close();
  statuses_.close();
  records_.close();
}

void ControllerTelemetry::log(hk::common::LogLevel level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  thread_.vlog_as(prefix_, level, format, args);
  va_end(args);
}

std::uint64_t ControllerTelemetry::dropped() const {
  return states_.dropped() + statuses_.dropped() + records_.dropped() +
         (own_thread_ ? own_thread_->dropped_lines() : 0);
}

void ControllerTelemetry::shape(int sensors, int motors) {
  const auto n = static_cast<std::size_t>(sensors), m = static_cast<std::size_t>(motors);
  states_.reshape([&](hk::ControllerState& s) {
    s.robot(config_.name);
    s.wire_version(hk::WIRE_VERSION_CURRENT);
    s.C().resize(m * n);
    s.A().resize(n * m);
    s.h().resize(m);
    s.b().resize(n);
  });
  records_.reshape([&](StepRecord& r) {
    r.x.resize(n);
    r.y.resize(m);
  });
}

void ControllerTelemetry::post_state(const hk::controller::HomeokineticController& c,
                                     std::uint64_t sensor_seq, bool frozen,
                                     std::uint64_t rejected_frames) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto& s = c.state();
  const auto& r = c.last_report();
  states_.push(
      [&](hk::ControllerState& out) {
        out.step(s.step - 1);
        out.sensor_seq(sensor_seq);
        out.stamp_ns(hk::common::wall_clock_ns());
        out.sensors(static_cast<uint16_t>(c.sensors()));
        out.motors(static_cast<uint16_t>(c.motors()));
        Eigen::Map<RowMajor>(out.C().data(), s.C.rows(), s.C.cols()) = s.C;
        Eigen::Map<RowMajor>(out.A().data(), s.A.rows(), s.A.cols()) = s.A;
        Eigen::Map<Eigen::VectorXd>(out.h().data(), s.h.size()) = s.h;
        Eigen::Map<Eigen::VectorXd>(out.b().data(), s.b.size()) = s.b;
        out.E(std::isfinite(r.E) ? r.E : -1.0);  // -1: undefined (singular)
        out.xi_norm(r.xi_norm);
        out.learn_controller(c.params().learn_controller);
        out.learn_model(c.params().learn_model);
        out.learning_frozen(frozen);
        out.rejected_frames(rejected_frames);
        out.singular_steps(r.singular ? 1 : 0);
      },
      wait_);
  posted_ = true;
  wake_if_filling(states_);
}

void ControllerTelemetry::post_record(std::uint64_t step, const Eigen::VectorXd& x,
                                      const Eigen::VectorXd& y, double E) {
  if (sensor_log_ == nullptr && motor_log_ == nullptr) return;
  records_.push(
      [&](StepRecord& r) {
        r.step = step;
        std::copy(x.data(), x.data() + std::min<std::size_t>(r.x.size(), x.size()), r.x.begin());
        std::copy(y.data(), y.data() + std::min<std::size_t>(r.y.size(), y.size()), r.y.begin());
        r.E = E;
      },
      wait_);
  posted_ = true;
  wake_if_filling(records_);
}

void ControllerTelemetry::post_statuses(const std::vector<hk::controller::RequestStatus>& statuses,
                                        hk::controller::ParameterAction action) {
  for (const auto& s : statuses) {
    statuses_.push(
        [&](StatusRecord& r) {
          r.status = s;
          r.log_refusal = action == hk::controller::ParameterAction::kSet &&
                          s.result != ParameterOutcome::kApplied &&
                          s.result != ParameterOutcome::kScheduled && !s.reason.empty();
        },
        wait_);
    wake_if_filling(statuses_);
  }
  if (!statuses.empty()) posted_ = true;
}

void ControllerTelemetry::post_health(const ControllerHealth& health) { health_in_.post(health); }

bool ControllerTelemetry::take_request(hk::controller::ParameterRequest& request) {
  if (!requests_.try_pop(request)) return false;
  posted_ = true;  // room again: requests waiting in the reader's history may come
  return true;
}

void ControllerTelemetry::end_of_pass() {
  if (!posted_) return;
  posted_ = false;
  thread_.wake();
}

// --- the telemetry thread ---

void ControllerTelemetry::work(std::int64_t now_ns) {
  take_parameter_requests();
  while (states_.pop(state_out_)) state_writer_.write(state_out_);
  while (statuses_.pop(status_out_)) {
    publish_status(status_out_.status);
    if (status_out_.log_refusal) {
      const auto& s = status_out_.status;
      rejections().event(now_ns, "refused parameter request", "%llu (%s): %s",
                         static_cast<unsigned long long>(s.id),
                         hk::common::log_excerpt(s.name.str()).c_str(),
                         hk::common::log_excerpt(s.reason.str(), 200).c_str());
    }
  }
  while (records_.pop(record_out_)) {
    if (sensor_log_ != nullptr) {
      hk::controller::write_sensor_log_row(sensor_log_, record_out_.x.data(),
                                           static_cast<int>(record_out_.x.size()));
    }
    if (motor_log_ != nullptr) {
      if (!motor_header_written_) {
        hk::controller::write_motor_log_header(motor_log_, static_cast<int>(record_out_.y.size()));
        motor_header_written_ = true;
      }
      hk::controller::write_motor_log_row(motor_log_, record_out_.step, record_out_.y.data(),
                                          static_cast<int>(record_out_.y.size()), record_out_.E);
    }
  }
  if (sensor_log_ != nullptr) std::fflush(sensor_log_);
  if (motor_log_ != nullptr) std::fflush(motor_log_);
}

// At most kRequests requests wait for the loop; the rest wait in the reader's history (bounded by
// its QoS: keep-last 32 per robot, so a flood overwrites the oldest requests, which then get no
// answer), so a flood of requests neither grows the memory nor holds the loop. A writer over its
// rate (WriterQuota) has its request dropped unanswered, and the thread stops taking requests
// until a token is due again (1/16 s): meanwhile a flood stays in the history, where Fast DDS
// overwrites it, and costs this thread nothing. At most kTakesPerPass samples are taken a pass:
// a fleet's robots share this thread, and a flood in one robot's partition (keyed for other
// robots, say, which no quota charges) must not keep the thread from the others. What is left
// is taken at a later pass (the loop's telemetry wakes the thread every few ticks, and the
// flood's own samples wake it), after the other robots have been served.
void ControllerTelemetry::take_parameter_requests() {
  if (quota_pause_until_ns_ != 0) {
    if (hk::common::monotonic_ns() < quota_pause_until_ns_) return;
    quota_pause_until_ns_ = 0;
    if (!params_paused_) thread_.attach(params_reader_.data_condition());
  }
  for (int taken = 0; taken < kTakesPerPass; ++taken) {
    if (!request_waiting_) {
      if (!params_reader_.take(update_, request_writer_)) return;
      const std::int64_t now = hk::common::monotonic_ns();
      if (update_.robot() != config_.name) {  // in this robot's partition, keyed for another
        rejections().event(now, "parameter request for another robot", "request %llu keyed '%s'",
                           static_cast<unsigned long long>(update_.request_id()),
                           hk::common::log_excerpt(update_.robot().to_string()).c_str());
        continue;
      }
      requests_seen_.fetch_add(1);
      if (!quota_.take(request_writer_, now)) {  // no answer: a flood costs no status writes
        over_quota_.fetch_add(1);
        rejections().event(now, "parameter requests over their writer's rate",
                           "request %llu from writer %s dropped unanswered (%.0f at once, then "
                           "%.0f a second)",
                           static_cast<unsigned long long>(update_.request_id()),
                           hk::common::guid_text(request_writer_).c_str(), kRequestBurst,
                           kRequestsPerSecond);
        quota_pause_until_ns_ = now + static_cast<std::int64_t>(1e9 / kRequestsPerSecond);
        if (!params_paused_) thread_.detach(params_reader_.data_condition());
        return;
      }
      request_from_wire(update_, request_in_);
      if (request_in_.values.size() > hk::MATRIX_MAX) {  // the wire bound, not enforced by Fast DDS
        hk::controller::RequestStatus s;
        s.id = request_in_.id;
        s.name = request_in_.name;
        s.result = ParameterOutcome::kWrongShape;
        s.reason.format("%zu values: more than an m x n matrix holds", request_in_.values.size());
        publish_status(s);
        rejections().event(hk::common::monotonic_ns(), "refused parameter request", "%llu (%s): %s",
                           static_cast<unsigned long long>(s.id),
                           hk::common::log_excerpt(s.name.str()).c_str(), s.reason.c_str());
        continue;
      }
      request_waiting_ = true;
    }
    if (!requests_.push([this](hk::controller::ParameterRequest& r) { r = request_in_; },
                        HandoffWait::kNever)) {
      // Full: the reader's data stays unread, so its condition stays triggered; the thread stops
      // waking on it until the loop has taken some (take_request() wakes the thread).
      if (!params_paused_) thread_.detach(params_reader_.data_condition());
      params_paused_ = true;
      return;
    }
    request_waiting_ = false;
    if (params_paused_) thread_.attach(params_reader_.data_condition());
    params_paused_ = false;
  }
}

void ControllerTelemetry::publish_status(const hk::controller::RequestStatus& s) {
  hk::ParameterStatus out;
  out.robot(config_.name);
  out.request_id(s.id);
  out.name(s.name.str());
  out.result(wire_result(s.result));
  out.value(s.value);
  out.min_value(s.min_value);
  out.max_value(s.max_value);
  out.reason(s.reason.str());
  out.step(s.step);
  status_writer_.write(out);
}

void ControllerTelemetry::each_second(std::int64_t now_ns) {
  rejections_.tick(now_ns);
  if (const ControllerHealth* h = health_in_.latest()) publish_health(*h, now_ns);
}

void ControllerTelemetry::publish_health(const ControllerHealth& h, std::int64_t now_ns) {
  const auto c = counters_ ? counters_() : hk::common::PinnedReaderCounters{};
  hk::common::FixedText<hk::REASON_MAX + 1> note;
  int others = 0;
  if (!hk::common::describe_loop_reader(c, now_ns, "plant", "sensor frames", config_.name,
                                        rejections(), 0, note, others)) {
    note = !h.started || !h.seen_frame ? "waiting for the first sensor frame"
           : h.frozen                  ? "no sensor frames: learning frozen"
                                       : "running";
  }
  if (others > most_other_plants_.load()) most_other_plants_ = others;
  hk::common::HealthFigures figures = h.figures;
  figures.rejected_frames = c.invalid;
  figures.learning_frozen = h.frozen || !h.started || !h.seen_frame;
  health_.publish(figures, note.view(), now_ns);
}

}  // namespace hk::node
