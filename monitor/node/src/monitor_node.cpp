// SPDX-License-Identifier: Apache-2.0
#include "hk/node/monitor_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/daemon_wait_set.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fastdds_log.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/common/writer_pin.hpp"
#include "hk/common/writer_table_json.hpp"
#include "hk/dashboard/dashboard_command.hpp"
#include "hk/dashboard/dashboard_server.hpp"
#include "hk/dashboard/live_robot.hpp"
#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/robot_analysis.hpp"
#include "hk/monitor/robot_monitor.hpp"
#include "hk/monitor/sample_admission.hpp"
#include "hk/node/parameter_commands.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

#include "foxglove_relay.hpp"
#include "monitored_robot.hpp"

namespace hk::node {
namespace {

using hk::common::DdsParticipant;
using hk::common::TopicReader;
using hk::common::TopicWriter;
using hk::monitor::Admission;
using hk::monitor::SpectrumKind;

// Frames the monitor can fall behind by before best-effort samples are lost (per robot).
constexpr int kLoopDepth = 2000;
constexpr int kStateDepth = 256;
// Samples of one kind a robot's dashboard frame holds at most (50 Hz x 0.1 s is 5).
constexpr std::size_t kLiveSamplesPerFrame = 512;

hk::monitor::SampleAdmission::Limits admission_limits() {
  hk::monitor::SampleAdmission::Limits l;
  l.max_sensors = static_cast<int>(hk::SENSORS_MAX);
  l.max_motors = static_cast<int>(hk::MOTORS_MAX);
  l.wire_version = hk::WIRE_VERSION_CURRENT;
  return l;
}

}  // namespace

class MonitorLoop {
 public:
  // One robot's partition with --robot, every robot's otherwise. The reports and the monitor's
  // health are written in the same partition: with --all, in "*", which every robot's readers
  // match (one writer per robot would be created while frames arrive, and a writer's creation
  // stalls Fast DDS's receive path for about 100 ms with ten robots starting: frames were lost).
  MonitorLoop(const MonitorNodeConfig& o, DdsParticipant& participant)
      : o_(o),
        participant_(participant),
        partition_(o.robot.empty() ? hk::topics::kEveryRobot : o.robot),
        sensors_(participant, hk::topics::kSensors, partition_,
                 hk::common::loop_reader_qos(kLoopDepth)),
        motors_(participant, hk::topics::kMotors, partition_,
                hk::common::loop_reader_qos(kLoopDepth)),
        state_(participant, hk::topics::kState, partition_,
               hk::common::state_reader_qos(kStateDepth)),
        pose_(participant, hk::topics::kPose, partition_, hk::common::state_reader_qos(kLoopDepth)),
        health_in_(participant, hk::topics::kHealth, partition_, hk::common::state_reader_qos(64)),
        report_(participant, hk::topics::kMonitorReport, partition_,
                hk::common::state_writer_qos(hk::common::kMaxFleetRobots)),
        health_out_(participant, hk::topics::kHealth, partition_,
                    hk::common::state_writer_qos(hk::common::kMaxFleetRobots)),
        admission_(o.robot, o.max_robots, admission_limits()) {
    live_ = o.view == ViewMode::kLive || (o.view == ViewMode::kAuto && isatty(STDOUT_FILENO) == 1);
    for (auto* c : {&sensors_.data_condition(), &motors_.data_condition(), &state_.data_condition(),
                    &pose_.data_condition(), &health_in_.data_condition()}) {
      wait_set_.attach(*c);
    }
    if (!o.http.empty()) start_dashboard();
  }

  void run() {
    const std::int64_t start = hk::common::monotonic_ns();
    std::int64_t last_view = start, last_figures = start;
    last_sample_ns_ = start;
    last_live_ns_ = start;
    while (!hk::common::shutdown_requested()) {
      wait_set_.wait_until(next_duty_ns(start, last_view, last_figures));
      take_all();
      const std::int64_t now = hk::common::monotonic_ns();
      if ((now - last_view) * 1e-9 >= o_.view_every_s) {
        periodic((now - last_view) * 1e-9);
        last_view = now;
      }
      if (!o_.no_figures && o_.figures_every_s > 0 &&
          (now - last_figures) * 1e-9 >= o_.figures_every_s) {
        for (auto& [name, r] : robots_) render(r);
        last_figures = now;
      }
      if (dashboard_ && (now - last_live_ns_) * 1e-9 >= o_.http_every_s) {
        publish_live();
        last_live_ns_ = now;
      }
      if (o_.duration_s > 0 && (now - start) * 1e-9 >= o_.duration_s) {
        log("--duration %.1f s reached", o_.duration_s);
        exit_reason_ = "duration";
        break;
      }
      if (o_.idle_exit_s > 0 && !robots_.empty() &&
          (now - last_sample_ns_) * 1e-9 >= o_.idle_exit_s) {
        log("no sample for %.1f s: exiting (--idle-exit)", o_.idle_exit_s);
        exit_reason_ = "idle";
        break;
      }
    }
    take_all();
    finish();
  }

 private:
  // The next view, figures, the duration's end or the idle exit: the wait's deadline.
  std::int64_t next_duty_ns(std::int64_t start, std::int64_t last_view,
                            std::int64_t last_figures) const {
    std::int64_t due = last_view + static_cast<std::int64_t>(o_.view_every_s * 1e9);
    if (!o_.no_figures && o_.figures_every_s > 0) {
      due = std::min(due, last_figures + static_cast<std::int64_t>(o_.figures_every_s * 1e9));
    }
    if (o_.duration_s > 0)
      due = std::min(due, start + static_cast<std::int64_t>(o_.duration_s * 1e9));
    if (o_.idle_exit_s > 0 && !robots_.empty()) {
      due = std::min(due, last_sample_ns_ + static_cast<std::int64_t>(o_.idle_exit_s * 1e9));
    }
    if (dashboard_) {
      due = std::min(due, last_live_ns_ + static_cast<std::int64_t>(o_.http_every_s * 1e9));
    }
    return due;
  }

  void start_dashboard() {
    hk::dashboard::DashboardServerConfig c;
    const std::string problem = hk::dashboard::parse_listen_address(o_.http, &c.listen);
    if (!problem.empty()) throw std::invalid_argument("--http " + o_.http + ": " + problem);
    c.web_root = o_.http_root;
    c.max_clients = static_cast<std::size_t>(o_.http_max_clients);
    c.accept_commands = o_.http_control;
    c.foxglove = !o_.no_foxglove;
    c.basin_curvature = o_.basin_curvature;
    if (!o_.http_token_file.empty()) c.token = random_token();
    c.allowed_origins = o_.http_origins;
    dashboard_ = std::make_unique<hk::dashboard::DashboardServer>(c);
    if (c.foxglove) {
      const std::uint32_t largest =
          std::max({sensor_type_.m_typeSize, motor_type_.m_typeSize, state_type_.m_typeSize,
                    pose_type_.m_typeSize, health_type_.m_typeSize, report_type_.m_typeSize,
                    answer_type_.m_typeSize});
      relay_ = std::make_unique<FoxgloveRelay>(*dashboard_, largest, o_.foxglove_max_hz);
    }
    answers_ =
        std::make_unique<AnswerReader>(participant_, hk::topics::kParamStatus, partition_,
                                       hk::common::params_reader_qos(hk::common::kMaxFleetRobots));
    wait_set_.attach(answers_->data_condition());
    log("dashboard at %s (live stream ws://%s:%d/live; parameter control %s)",
        dashboard_->url().c_str(), c.listen.host.c_str(), dashboard_->port(),
        o_.http_control ? "on: the page writes to hk/params" : "off");
    if (!c.token.empty()) {
      hk::common::write_file_atomically(o_.http_token_file, c.token + "\n", 0600);
      log("the dashboard's streams need its token, in %s: open %s/?token=TOKEN",
          o_.http_token_file.c_str(), dashboard_->url().c_str());
    }
    if (relay_) {
      log("Foxglove at %s (subprotocol %s: every robot's hk/* topics as CDR, and its scene; at "
          "most %g messages a second per channel)",
          dashboard_->foxglove_url().c_str(), hk::dashboard::kFoxgloveSubprotocol,
          o_.foxglove_max_hz);
    }
  }

  // 128 bits from the kernel's generator, as 32 hex digits.
  static std::string random_token() {
    unsigned char bytes[16];
    FILE* random = std::fopen("/dev/urandom", "rb");
    const bool read =
        random != nullptr && std::fread(bytes, 1, sizeof bytes, random) == sizeof bytes;
    if (random != nullptr) std::fclose(random);
    if (!read) throw std::runtime_error("--http-token: cannot read /dev/urandom");
    std::string token;
    char hex[3];
    for (unsigned char b : bytes) {
      std::snprintf(hex, sizeof hex, "%02x", b);
      token += hex;
    }
    return token;
  }

  // Every robot's news since the last tick, one frame each, to the dashboard's clients.
  void publish_live() {
    if (o_.http_control) {
      for (const auto& c : dashboard_->take_commands()) command(c.client, c.text);
    }
    for (auto& [name, r] : robots_) {
      if (r.live && r.live->has_news()) dashboard_->publish(r.live->frame_json());
    }
  }

  void log(const char* format, ...) const __attribute__((format(printf, 2, 3))) {
    char line[900];
    va_list args;
    va_start(args, format);
    std::vsnprintf(line, sizeof line, format, args);
    va_end(args);
    hk::common::log_printf(hk::common::LogLevel::kInfo, "hk-monitor: %s", line);
  }

  // A sample keyed `robot` from `writer` (SampleAdmission::sample), logged when refused.
  bool accepted(const std::string& robot, const hk::common::WriterGuid& writer) {
    const std::int64_t now = hk::common::monotonic_ns();
    switch (admission_.sample(robot, writer, participant_.writer_partitions())) {
      case Admission::kAdmitted:
        return true;
      case Admission::kBadName:
        rejections_.event(now, "sample with a bad robot name", "'%s': %s",
                          hk::common::log_excerpt(robot).c_str(),
                          hk::common::robot_name_problem(robot).c_str());
        return false;
      case Admission::kOutsidePartition:
        rejections_.event(now, "sample outside its robot's partition",
                          "a sample of robot %s from writer %s, which does not publish in that "
                          "robot's partition%s",
                          hk::common::log_excerpt(robot).c_str(),
                          hk::common::guid_text(writer).c_str(),
                          participant_.writer_partitions().refusal_note());
        return false;
      default:
        return false;
    }
  }

  // The robot's entry, made on its first admitted sample (SampleAdmission::new_robot).
  MonitoredRobot* entry(const std::string& robot, int n, int m) {
    auto found = robots_.find(robot);
    if (found != robots_.end()) return &found->second;
    const Admission verdict = admission_.new_robot(n, m, robots_.size());
    if (verdict == Admission::kBadShape) {
      rejections_.event(hk::common::monotonic_ns(), "robot of an impossible size",
                        "%s: n = %d sensors, m = %d motors (1 to %u and 1 to %u): not tracked",
                        robot.c_str(), n, m, static_cast<unsigned>(hk::SENSORS_MAX),
                        static_cast<unsigned>(hk::MOTORS_MAX));
    }
    if (verdict == Admission::kTooManyRobots) {
      rejections_.event(hk::common::monotonic_ns(), "robot not tracked",
                        "%s: already tracking %d robots (--max-robots)", robot.c_str(),
                        o_.max_robots);
    }
    if (verdict != Admission::kAdmitted) return nullptr;
    MonitoredRobot r;
    try {
      r.monitor =
          std::make_unique<hk::monitor::RobotMonitor>(o_.out, robot, n, m, o_.analysis, o_.max_hz);
    } catch (const std::exception& e) {
      admission_.refuse();
      rejections_.event(hk::common::monotonic_ns(), "robot not tracked", "%s: %s", robot.c_str(),
                        e.what());
      return nullptr;
    }
    r.name = robot;
    r.figures = std::make_unique<hk::monitor::FigureRenderer>("hk-monitor: " + robot);
    if (dashboard_) {
      r.live = std::make_unique<hk::dashboard::LiveRobot>(robot, n, m, kLiveSamplesPerFrame);
    }
    if (relay_) relay_->add_robot(robot);
    if (dashboard_ && o_.http_control) {  // the robot's own partition, as hk-param writes
      auto writer = std::make_unique<ParamWriter>(participant_, hk::topics::kParams, robot,
                                                  hk::common::params_writer_qos());
      param_writers_[robot] = std::move(writer);
    }
    log("%s: n = %d sensors, m = %d motors; records in %s", robot.c_str(), n, m,
        r.monitor->dir().c_str());
    return &(robots_[robot] = std::move(r));
  }

  void log_other_version(const std::string& robot, const char* what, unsigned version) {
    rejections_.event(hk::common::monotonic_ns(), "sample of another wire version",
                      "%s: a %s with wire_version %u, this monitor reads %u",
                      hk::common::log_excerpt(robot).c_str(), what, version,
                      static_cast<unsigned>(hk::WIRE_VERSION_CURRENT));
  }

  // A loop frame of a tracked robot (SampleAdmission::frame), counted and logged when refused.
  bool admit(MonitoredRobot& r, hk::common::WriterPin& pin, unsigned version,
             const std::vector<double>& values, int size, const hk::common::WriterGuid& writer,
             const char* what) {
    const std::int64_t now = hk::common::monotonic_ns();
    switch (admission_.frame(pin, version, values.data(), values.size(), size, writer, now)) {
      case Admission::kAdmitted:
        return true;
      case Admission::kOtherWireVersion:
        log_other_version(r.name, what, version);
        return false;
      case Admission::kInvalid:
        ++r.invalid_frames;
        rejections_.event(now, "invalid frame", "%s: a %s with %zu values (expected %d) or NaN",
                          r.name.c_str(), what, values.size(), size);
        return false;
      case Admission::kForeignWriter:
        ++r.foreign_frames;
        rejections_.event(now, "frame of another writer",
                          "%s: a %s from writer %s while following %s", r.name.c_str(), what,
                          hk::common::guid_text(writer).c_str(),
                          hk::common::guid_text(pin.writer()).c_str());
        return false;
      default:
        return false;
    }
  }

  MonitoredRobot* existing(const std::string& robot) {
    auto found = robots_.find(robot);
    return found == robots_.end() ? nullptr : &found->second;
  }

  void take_all() {
    take_answers();
    hk::common::WriterGuid writer{};
    while (sensors_.take(sensor_, writer)) {
      const std::string robot = sensor_.robot().to_string();
      if (!accepted(robot, writer)) continue;
      if (existing(robot) == nullptr) {
        const Admission first =
            admission_.first_frame(sensor_.wire_version(), sensor_.x().data(), sensor_.x().size());
        if (first == Admission::kOtherWireVersion) {
          log_other_version(robot, "sensor frame", sensor_.wire_version());
          continue;
        }
        if (first != Admission::kAdmitted) {
          rejections_.event(hk::common::monotonic_ns(), "invalid frame",
                            "%s: a first sensor frame with NaN or Inf: no entry made",
                            robot.c_str());
          continue;
        }
      }
      MonitoredRobot* r = entry(robot, static_cast<int>(sensor_.x().size()), sensor_.motor_count());
      if (r == nullptr || !admit(*r, r->sensor_writer, sensor_.wire_version(), sensor_.x(),
                                 r->monitor->analysis().sensors(), writer, "sensor frame")) {
        continue;
      }
      last_sample_ns_ = hk::common::monotonic_ns();
      r->monitor->sensors(sensor_.seq(), sensor_.sim_time_s(), sensor_.x().data(),
                          static_cast<int>(sensor_.x().size()));
      if (relay_) relay_->relay(robot, FoxgloveRelay::kSensors, sensor_type_, sensor_);
      if (r->live) {
        r->live->sensors(sensor_.seq(), sensor_.sim_time_s(), sensor_.x().data(),
                         sensor_.stamp_ns());
        live_spectra(*r, SpectrumKind::kSensors);
      }
    }
    while (motors_.take(motor_, writer)) {
      MonitoredRobot* r = existing(motor_.robot().to_string());
      if (r == nullptr || !accepted(r->name, writer) ||
          !admit(*r, r->motor_writer, motor_.wire_version(), motor_.y(),
                 r->monitor->analysis().motors(), writer, "motor frame")) {
        continue;
      }
      r->monitor->motors(motor_.seq(), motor_.y().data(), static_cast<int>(motor_.y().size()));
      if (relay_) {
        relay_->relay(r->name, FoxgloveRelay::kMotors, motor_type_, motor_);
        r->motors_now.assign(motor_.y().begin(), motor_.y().end());
      }
      if (r->live) {
        r->live->motors(motor_.seq(), motor_.y().data());
        live_spectra(*r, SpectrumKind::kMotors);
      }
    }
    while (state_.take(state_sample_, writer)) {
      const std::string robot = state_sample_.robot().to_string();
      if (!accepted(robot, writer)) continue;
      if (admission_.wire_version(state_sample_.wire_version()) != Admission::kAdmitted) {
        log_other_version(robot, "state", state_sample_.wire_version());
        continue;
      }
      const int n = state_sample_.sensors(), m = state_sample_.motors();
      const std::size_t nm = static_cast<std::size_t>(n) * static_cast<std::size_t>(m);
      const auto& A = state_sample_.A();
      const auto& C = state_sample_.C();
      const auto& h = state_sample_.h();
      const auto& b = state_sample_.b();
      const bool sized = A.size() == nm && C.size() == nm &&
                         h.size() == static_cast<std::size_t>(m) &&
                         b.size() == static_cast<std::size_t>(n);
      MonitoredRobot* r = existing(robot);
      // Whole and finite before it may make the robot's entry (and so its shape); for a robot
      // tracked already, the analysis refuses and counts a model that is not finite.
      if (r == nullptr && sized && hk::monitor::all_finite(A.data(), A.size()) &&
          hk::monitor::all_finite(C.data(), C.size()) &&
          hk::monitor::all_finite(h.data(), h.size()) &&
          hk::monitor::all_finite(b.data(), b.size())) {
        r = entry(robot, n, m);
        if (r == nullptr) continue;  // not tracked: counted by the admission
      }
      hk::monitor::StateRecord s;
      s.step = state_sample_.step();
      s.seq = state_sample_.sensor_seq();
      s.E = state_sample_.E();
      s.xi_norm = state_sample_.xi_norm();
      s.A = A.data();
      s.C = C.data();
      s.h = h.data();
      s.b = b.data();
      s.learn_controller = state_sample_.learn_controller();
      s.learn_model = state_sample_.learn_model();
      s.frozen = state_sample_.learning_frozen();
      if (r == nullptr || !sized || !r->monitor->state(s, n, m)) {
        ++malformed_states_;
        rejections_.event(hk::common::monotonic_ns(), "malformed state",
                          "%s: step %llu (n = %d, m = %d, %zu entries of A; NaN or Inf counts)",
                          robot.c_str(), static_cast<unsigned long long>(state_sample_.step()), n,
                          m, A.size());
        continue;
      }
      if (relay_) relay_->relay(robot, FoxgloveRelay::kState, state_type_, state_sample_);
      r->state_step = state_sample_.step();
      r->E = state_sample_.E();
      r->learning_frozen = state_sample_.learning_frozen();
      r->learn_controller = state_sample_.learn_controller();
      if (r->live) live_model(*r, s);
      // The controller answers a list once it runs: asked at its first state.
      const auto writer_of = param_writers_.find(r->name);
      if (!r->parameters_asked && writer_of != param_writers_.end()) {
        ask_parameters(r->name, *writer_of->second);
        r->parameters_asked = true;
      }
    }
    while (pose_.take(pose_sample_, writer)) {
      MonitoredRobot* r = existing(pose_sample_.robot().to_string());
      if (r == nullptr || !accepted(r->name, writer)) continue;
      hk::monitor::PoseRecord p;
      p.seq = pose_sample_.seq();
      p.t = pose_sample_.sim_time_s();
      p.position = pose_sample_.position_m().data();
      p.orientation = pose_sample_.orientation().data();
      p.velocity = pose_sample_.linear_velocity_m_s().data();
      p.angular_velocity = pose_sample_.angular_velocity_rad_s().data();
      r->monitor->pose(p);
      if (r->live) r->live->pose(p.t, p.position[0], p.position[1]);
      if (relay_) {
        relay_->relay(r->name, FoxgloveRelay::kPose, pose_type_, pose_sample_);
        hk::dashboard::ScenePose body;
        body.stamp_ns = hk::common::wall_clock_ns();
        std::copy_n(p.position, 3, body.position);
        std::copy_n(p.orientation, 4, body.orientation);
        body.motors = r->motors_now.data();
        body.motor_count = static_cast<int>(r->motors_now.size());
        relay_->scene(r->name, body);
      }
    }
    while (health_in_.take(health_sample_, writer)) {
      MonitoredRobot* r = existing(health_sample_.robot().to_string());
      const std::string daemon = health_sample_.daemon().to_string();
      // Only a robot's plant and controller are kept (a map keyed by any name would grow).
      if (r == nullptr || (daemon != "plant" && daemon != "controller") ||
          !accepted(r->name, writer)) {
        continue;
      }
      if (admission_.wire_version(health_sample_.wire_version()) != Admission::kAdmitted) {
        log_other_version(r->name, "health sample", health_sample_.wire_version());
        continue;
      }
      if (!std::isfinite(health_sample_.rate_hz()) ||
          !std::isfinite(health_sample_.wakeup_latency_p50_us()) ||
          !std::isfinite(health_sample_.wakeup_latency_p99_us()) ||
          !std::isfinite(health_sample_.wakeup_latency_max_us())) {
        ++r->invalid_health;
        rejections_.event(hk::common::monotonic_ns(), "invalid health sample",
                          "%s: the %s's rate or wake-up latency is NaN or Inf", r->name.c_str(),
                          daemon.c_str());
        continue;
      }
      r->health[daemon] = health_sample_;
      if (relay_) relay_->relay(r->name, FoxgloveRelay::kHealth, health_type_, health_sample_);
      hk::monitor::RobotRecords::HealthRecord h;
      h.wall_s = (hk::common::monotonic_ns() - start_ns_) * 1e-9;
      h.daemon = daemon == "plant" ? 0 : daemon == "controller" ? 1 : 2;
      h.steps = health_sample_.steps();
      h.rate_hz = health_sample_.rate_hz();
      h.overruns = health_sample_.overruns();
      h.deadline_misses = health_sample_.deadline_misses();
      h.rejected_frames = health_sample_.rejected_frames();
      h.wakeup_p50_us = health_sample_.wakeup_latency_p50_us();
      h.wakeup_p99_us = health_sample_.wakeup_latency_p99_us();
      h.wakeup_max_us = health_sample_.wakeup_latency_max_us();
      h.learning_frozen = health_sample_.learning_frozen();
      r->monitor->health(h);
      if (r->live) {
        hk::dashboard::DaemonHealthView v;
        v.steps = h.steps;
        v.rate_hz = h.rate_hz;
        v.deadline_misses = h.deadline_misses;
        v.overruns = h.overruns;
        v.rejected_frames = h.rejected_frames;
        v.wakeup_p99_us = h.wakeup_p99_us;
        v.learning_frozen = h.learning_frozen;
        v.note = health_sample_.note().to_string();
        r->live->health(daemon, v);
      }
    }
  }

  // A parameter request from the page (--http-control), to the robot's controller on hk/params.
  // A refused one is logged and its reason sent back to the page that sent it:
  // {"type": "refused", "robot": NAME or null, "reason": TEXT}.
  void command(std::uint64_t client, const std::string& text) {
    const std::int64_t now = hk::common::monotonic_ns();
    hk::dashboard::DashboardCommand c;
    std::string problem = hk::dashboard::parse_dashboard_command(text, &c);
    const auto writer = problem.empty() ? param_writers_.find(c.robot) : param_writers_.end();
    if (problem.empty() && writer == param_writers_.end()) problem = "no such robot tracked";
    hk::ParameterUpdate u;
    if (problem.empty() && c.type == hk::dashboard::DashboardCommand::Type::kSet) {
      char value[40];
      std::snprintf(value, sizeof value, "%.17g", c.value);
      problem =
          hk::node::make_set(c.robot, hk::node::wire_name(c.name), value, -1, ++request_id_, u);
    }
    if (!problem.empty()) {
      rejections_.event(now, "dashboard command refused", "%s: %s",
                        hk::common::log_excerpt(text).c_str(), problem.c_str());
      nlohmann::json refused = {{"type", "refused"}, {"robot", nullptr}, {"reason", problem}};
      if (hk::common::robot_name_problem(c.robot).empty()) refused["robot"] = c.robot;
      dashboard_->reply(client,
                        refused.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
      return;
    }
    if (c.type == hk::dashboard::DashboardCommand::Type::kList) {
      ask_parameters(c.robot, *writer->second);
      return;
    }
    commands_log_.event(now, "parameter request from the dashboard", "%s: %s = %g (request %llu)",
                        c.robot.c_str(), c.name.c_str(), c.value,
                        static_cast<unsigned long long>(u.request_id()));
    writer->second->write(u);
  }

  using ParamWriter = TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType>;
  void ask_parameters(const std::string& robot, ParamWriter& writer) {
    hk::ParameterUpdate u;
    u.robot(robot);
    u.request_id(++request_id_);
    u.action(hk::PARAM_LIST);
    u.apply_at_step(-1);
    list_ids_[list_next_++ % list_ids_.size()] = u.request_id();
    writer.write(u);
  }

  // A new column of the robot's sensor or motor spectra, up to --max-hz, for the dashboard.
  void live_spectra(MonitoredRobot& r, SpectrumKind kind) {
    const auto& a = r.monitor->analysis();
    double& last = r.live_spectrum_t[kind == SpectrumKind::kSensors ? 0 : 1];
    const double t = a.spectrum_time_s(kind);
    const auto& spectra = a.spectra(kind);
    if (t == last || spectra.empty()) return;
    last = t;
    const auto& first = *spectra.front();
    std::size_t bins = 0;
    while (bins < first.power().size() && first.bin_hz(bins) <= o_.max_hz) ++bins;
    r.live_columns.resize(spectra.size() * bins);
    for (std::size_t c = 0; c < spectra.size(); ++c) {
      std::copy_n(spectra[c]->power().begin(), bins, r.live_columns.begin() + c * bins);
    }
    r.live->spectrum(kind == SpectrumKind::kMotors, t, r.live_columns.data(),
                     static_cast<int>(bins), first.bin_hz(1));
  }

  void take_answers() {
    hk::common::WriterGuid writer{};
    while (answers_ && answers_->take(answer_sample_, writer)) {
      MonitoredRobot* r = existing(answer_sample_.robot().to_string());
      if (r == nullptr || !r->live || !accepted(r->name, writer)) continue;
      // Only the robot's controller answers: the participant of its pinned motor writer.
      const hk::common::WriterGuid none{};
      if (r->motor_writer.writer() == none ||
          !hk::common::same_participant(writer, r->motor_writer.writer())) {
        ++r->foreign_answers;
        rejections_.event(hk::common::monotonic_ns(), "parameter answer of another participant",
                          "%s: an hk/param_status sample from writer %s, not of the controller "
                          "it follows (%s)",
                          r->name.c_str(), hk::common::guid_text(writer).c_str(),
                          hk::common::guid_text(r->motor_writer.writer()).c_str());
        continue;
      }
      hk::dashboard::ParameterAnswer a;
      a.step = answer_sample_.step();
      a.t = r->monitor->analysis().sim_time_s();
      a.name = answer_sample_.name().to_string();
      a.result = hk::node::result_name(answer_sample_.result());
      a.reason = answer_sample_.reason().to_string();
      a.value = answer_sample_.value();
      a.applied = answer_sample_.result() == hk::PARAM_APPLIED;
      a.listing = std::find(list_ids_.begin(), list_ids_.end(), answer_sample_.request_id()) !=
                  list_ids_.end();
      r->live->parameter(a);
      if (relay_) relay_->relay(r->name, FoxgloveRelay::kParamStatus, answer_type_, answer_sample_);
    }
  }

  // A state the analysis took: det A and the singular values as it computed them.
  void live_model(MonitoredRobot& r, const hk::monitor::StateRecord& s) {
    const auto& a = r.monitor->analysis();
    hk::dashboard::ModelSample live;
    live.step = s.step;
    live.seq = s.seq;
    live.t = a.time_of_seq(s.seq);
    live.det_A = a.model().det;
    live.sigma_max = a.model().singular_values.front();
    live.sigma_min = a.model().singular_values.back();
    live.E = s.E;
    live.xi_norm = s.xi_norm;
    live.A = s.A;
    live.C = s.C;
    live.learn_controller = s.learn_controller;
    live.learn_model = s.learn_model;
    live.frozen = s.frozen;
    r.live->model(live);
  }

  void periodic(double interval_s) {
    rejections_.tick(hk::common::monotonic_ns());
    commands_log_.tick(hk::common::monotonic_ns());
    hk::common::tick_fastdds_log(hk::common::monotonic_ns());
    for (auto& [name, r] : robots_) {
      r.monitor->flush();
      const auto& c = r.monitor->analysis().counters();
      r.rate_hz = (c.sensor_frames - r.frames_at_last_view) / interval_s;
      r.frames_at_last_view = c.sensor_frames;
      publish_report(r);
      publish_health(r);
    }
    show();
  }

  void publish_report(const MonitoredRobot& r) {
    const auto& a = r.monitor->analysis();
    report_sample_.robot(r.name);
    report_sample_.stamp_ns(hk::common::wall_clock_ns());
    report_sample_.step(r.state_step);
    report_sample_.sim_time_s(a.sim_time_s());
    report_sample_.det_A(a.has_model() ? a.model().det : std::numeric_limits<double>::quiet_NaN());
    report_sample_.singular_values_A(a.has_model() ? a.model().singular_values
                                                   : std::vector<double>{});
    report_sample_.window_s(o_.analysis.motors.window_s);
    report_sample_.hop_s(o_.analysis.motors.hop_s);
    auto& f = report_sample_.dominant_frequency_hz();
    auto& p = report_sample_.dominant_power();
    f.clear();
    p.clear();
    for (SpectrumKind kind : {SpectrumKind::kSensors, SpectrumKind::kMotors}) {
      for (const auto& s : a.spectra(kind)) {
        f.push_back(s->dominant_hz());
        p.push_back(s->dominant_power());
      }
    }
    report_sample_.E(r.E);
    report_sample_.rate_hz(r.rate_hz);
    std::uint64_t misses = 0, rejected = 0;
    for (const auto& [daemon, h] : r.health) {
      misses += h.deadline_misses();
      rejected += h.rejected_frames();
    }
    report_sample_.deadline_misses(misses);
    report_sample_.rejected_frames(rejected);
    report_.write(report_sample_);
    if (relay_) relay_->relay(r.name, FoxgloveRelay::kMonitorReport, report_type_, report_sample_);
  }

  void publish_health(const MonitoredRobot& r) {
    const auto& c = r.monitor->analysis().counters();
    health_out_sample_.robot(r.name);
    health_out_sample_.daemon("monitor");
    health_out_sample_.wire_version(hk::WIRE_VERSION_CURRENT);
    health_out_sample_.stamp_ns(hk::common::wall_clock_ns());
    health_out_sample_.steps(c.sensor_frames);
    health_out_sample_.rate_hz(r.rate_hz);
    health_out_sample_.deadline_misses(0);
    health_out_sample_.rejected_frames(c.size_mismatches + c.non_finite_models +
                                       c.implausible_rates);
    char note[hk::REASON_MAX + 1];
    std::snprintf(note, sizeof note,
                  "missed %llu sensor and %llu motor frames; refused %llu bad names, %llu robots, "
                  "%llu samples outside their robot's partition",
                  static_cast<unsigned long long>(c.missed_sensor_frames),
                  static_cast<unsigned long long>(c.missed_motor_frames),
                  static_cast<unsigned long long>(admission_.counters().bad_names),
                  static_cast<unsigned long long>(admission_.counters().refused_robots),
                  static_cast<unsigned long long>(admission_.counters().outside_partition));
    health_out_sample_.note(note);
    health_out_.write(health_out_sample_);
    if (relay_) relay_->relay(r.name, FoxgloveRelay::kHealth, health_type_, health_out_sample_);
  }

  // Live: the blocks redrawn in place. Lines: one line per robot ("  " separated parts).
  void show() {
    if (o_.view == ViewMode::kNone) return;
    show_robots(robots_, live_, o_.domain);
  }

  void render(MonitoredRobot& r) {
    r.monitor->flush();
    r.figures->render(r.monitor->figure_inputs(r.name));
  }

  void finish() {
    nlohmann::json& summary = summary_;
    summary = {{"robots", nlohmann::json::object()},
               {"cpu_s", hk::common::cpu_seconds()},
               {"malformed_states", malformed_states_},
               {"rejected_robot_names", admission_.counters().bad_names},
               {"refused_robots", admission_.counters().refused_robots},
               {"wrong_wire_version", admission_.counters().other_wire_version},
               {"outside_partition", admission_.counters().outside_partition},
               {"bad_shape", admission_.counters().bad_shape},
               {"bad_first_frames", admission_.counters().bad_first_frames},
               {"exit", exit_reason_}};
    summary.update(hk::common::writer_table_json(participant_.writer_partitions()));
    if (dashboard_) {
      const auto d = dashboard_->counters();
      summary["dashboard"] = {{"url", dashboard_->url()},
                              {"clients_served", d.clients_served},
                              {"clients_refused", d.clients_refused},
                              {"frames_published", d.frames_published},
                              {"frames_not_handed_over", d.frames_not_handed_over},
                              {"frames_sent", d.frames_sent},
                              {"frames_dropped_for_clients", d.frames_dropped_for_clients},
                              {"pages_served", d.pages_served},
                              {"bad_requests", d.bad_requests},
                              {"client_messages", d.client_messages},
                              {"commands_taken", d.commands_taken},
                              {"commands_dropped", d.commands_dropped},
                              {"connections_refused", d.connections_refused},
                              {"clients_closed_stalled", d.clients_closed_stalled},
                              {"clients_closed_pinging", d.clients_closed_pinging},
                              {"foxglove_url", relay_ ? dashboard_->foxglove_url() : ""},
                              {"foxglove_clients_served", d.foxglove_clients_served},
                              {"foxglove_messages_sent", d.foxglove_messages_sent},
                              {"foxglove_messages_dropped", d.foxglove_messages_dropped},
                              {"foxglove_messages_thinned", relay_ ? relay_->thinned() : 0},
                              {"foxglove_not_serialized", relay_ ? relay_->not_serialized() : 0},
                              {"foxglove_statuses_not_sent", d.foxglove_statuses_not_sent},
                              {"streams_without_token", d.streams_without_token},
                              {"foxglove_requests_refused", d.foxglove_requests_refused},
                              {"channels_advertised", d.channels_advertised},
                              {"channels_refused", d.channels_refused}};
    }
    for (auto& [name, r] : robots_) {
      r.monitor->flush();
      bool figures_ok = true;
      if (!o_.no_figures) {
        r.figures->finish();
        hk::monitor::FigureInputs last = r.monitor->figure_inputs(r.name);
        last.svg = true;  // the run's final figures, also as SVG
        figures_ok = r.figures->render(last) && r.figures->finish();
      }
      const auto& a = r.monitor->analysis();
      const auto& c = a.counters();
      summary["robots"][name] = {{"dir", r.monitor->dir()},
                                 {"sensor_frames", c.sensor_frames},
                                 {"motor_frames", c.motor_frames},
                                 {"state_samples", c.state_samples},
                                 {"missed_sensor_frames", c.missed_sensor_frames},
                                 {"missed_motor_frames", c.missed_motor_frames},
                                 {"repeated_frames", c.repeated_frames},
                                 {"plant_restarts", c.plant_restarts},
                                 {"size_mismatches", c.size_mismatches},
                                 {"non_finite_models", c.non_finite_models},
                                 {"implausible_rates", c.implausible_rates},
                                 {"foreign_frames", r.foreign_frames},
                                 {"invalid_frames", r.invalid_frames},
                                 {"invalid_health", r.invalid_health},
                                 {"foreign_answers", r.foreign_answers},
                                 {"sample_rate_hz", a.sample_rate_hz()},
                                 {"sim_time_s", a.sim_time_s()},
                                 {"figures", !o_.no_figures && figures_ok}};
      hk::common::write_file_atomically(r.monitor->dir() + "/monitor.json",
                                        summary["robots"][name].dump(2) + "\n");
      log("%s: %llu sensor frames (%llu missed), %llu motor frames (%llu missed), %llu states; "
          "%s",
          name.c_str(), static_cast<unsigned long long>(c.sensor_frames),
          static_cast<unsigned long long>(c.missed_sensor_frames),
          static_cast<unsigned long long>(c.motor_frames),
          static_cast<unsigned long long>(c.missed_motor_frames),
          static_cast<unsigned long long>(c.state_samples),
          o_.no_figures ? "no figures (--no-figures)"
          : figures_ok  ? ("figures in " + r.monitor->dir()).c_str()
                        : "figures failed");
    }
    std::filesystem::create_directories(o_.out);  // no robot seen: no robot folder made it
    hk::common::write_file_atomically(o_.out + "/monitor.json", summary.dump(2) + "\n");
  }

  const MonitorNodeConfig& o_;
  DdsParticipant& participant_;
  const std::string partition_;
  TopicReader<hk::SensorFrame, hk::SensorFramePubSubType> sensors_;
  TopicReader<hk::MotorFrame, hk::MotorFramePubSubType> motors_;
  TopicReader<hk::ControllerState, hk::ControllerStatePubSubType> state_;
  TopicReader<hk::PlantPose, hk::PlantPosePubSubType> pose_;
  TopicReader<hk::DaemonHealth, hk::DaemonHealthPubSubType> health_in_;
  TopicWriter<hk::MonitorReport, hk::MonitorReportPubSubType> report_;
  TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType> health_out_;
  hk::monitor::SampleAdmission admission_;
  std::map<std::string, MonitoredRobot> robots_;
  hk::SensorFrame sensor_;
  hk::MotorFrame motor_;
  hk::ControllerState state_sample_;
  hk::PlantPose pose_sample_;
  hk::DaemonHealth health_sample_, health_out_sample_;
  hk::MonitorReport report_sample_;
  std::int64_t last_sample_ns_ = 0, last_live_ns_ = 0;
  std::unique_ptr<hk::dashboard::DashboardServer> dashboard_;  // with --http only
  using AnswerReader = TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType>;
  std::unique_ptr<AnswerReader> answers_;  // hk/param_status, with the dashboard only
  hk::ParameterStatus answer_sample_;
  // Foxglove clients (with the dashboard, unless --no-foxglove): the samples again, as CDR.
  std::unique_ptr<FoxgloveRelay> relay_;
  hk::SensorFramePubSubType sensor_type_;
  hk::MotorFramePubSubType motor_type_;
  hk::ControllerStatePubSubType state_type_;
  hk::PlantPosePubSubType pose_type_;
  hk::DaemonHealthPubSubType health_type_;
  hk::MonitorReportPubSubType report_type_;
  hk::ParameterStatusPubSubType answer_type_;
  std::map<std::string, std::unique_ptr<ParamWriter>> param_writers_;  // --http-control only
  std::array<std::uint64_t, 64> list_ids_{};  // the monitor's newest list requests
  std::size_t list_next_ = 0;
  std::uint64_t request_id_ = static_cast<std::uint64_t>(hk::common::wall_clock_ns());
  const std::int64_t start_ns_ = hk::common::monotonic_ns();
  std::uint64_t malformed_states_ = 0;
  const char* exit_reason_ = "signal";  // or "duration", "idle"
  hk::common::DaemonWaitSet wait_set_;  // every reader, and the shutdown
  hk::common::RateLimitedLog rejections_{"hk-monitor", {}, &hk::common::warning_sink};
  hk::common::RateLimitedLog commands_log_{"hk-monitor", {}, &hk::common::info_sink};
  bool live_ = false;
  nlohmann::json summary_;

 public:
  const nlohmann::json& summary() const { return summary_; }
};

MonitorNode::MonitorNode(const MonitorNodeConfig& config, hk::common::DdsParticipant& participant)
    : loop_(std::make_unique<MonitorLoop>(config, participant)) {}
MonitorNode::~MonitorNode() = default;
void MonitorNode::run() { loop_->run(); }
const nlohmann::json& MonitorNode::summary() const { return loop_->summary(); }

}  // namespace hk::node
