// SPDX-License-Identifier: Apache-2.0
// hk-plant: a simulated robot as a DDS daemon. Publishes hk/sensors (every control interval) and
// hk/pose, applies hk/motors frames addressed to its own name.
//
//   realtime  a fixed-rate loop at the control rate: newest motor frame in, physics steps,
//             sensors out. No motor frame for longer than --motor-deadline: motors go to zero
//             (the safe state), logged once, until frames return.
//   lockstep  publish frame k, wait for the motor frame answering k, step, repeat: as fast as
//             the machine allows, deterministic for a given seed. A lost frame is re-published
//             every --resend seconds; the wait is reported every 5 s.
// Bad motor frames (wrong length, NaN/Inf) are rejected and counted, never applied. SIGINT or
// SIGTERM ends it cleanly with a one-line summary.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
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
#include "hk/plant/plant.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"

namespace {

using hk::common::DdsParticipant;
using SensorWriter = hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType>;
using PoseWriter = hk::common::TopicWriter<hk::PlantPose, hk::PlantPosePubSubType>;
using MotorReader = hk::common::PinnedReader<hk::MotorFrame, hk::MotorFramePubSubType>;

constexpr std::chrono::milliseconds kLingerBeforeLeaving{300};

struct Options {
  std::string robot = "sphere";
  std::string sensors;  // default by robot
  std::string env = "flat";
  std::string name = "robot";
  std::string mode = "realtime";
  double step_s = 0.01;
  int control_interval = 2;
  double noise = 0.0;
  std::uint64_t seed = 1;
  int domain = 0;
  std::string profile = "default";
  double motor_deadline_s = 0.0;  // 0: five control periods
  double resend_s = 0.2;
  std::uint64_t frames = 0;  // 0: until a signal
  std::string stats_json;
  bool realtime_priority = false;
  int wait_readers = 0;
  double wait_readers_timeout_s = 30.0;
};

struct Counters {
  double run_s = 0;                         // wall time of the loop
  hk::common::LatencyHistogram round_trip;  // lockstep: frame published -> its answer applied
  std::uint64_t frames = 0;
  std::uint64_t motor_frames = 0;
  std::uint64_t rejected = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t resends = 0;
};

class PlantNode {
 public:
  PlantNode(const Options& o, hk::plant::Plant& plant, DdsParticipant& participant)
      : options_(o),
        plant_(plant),
        participant_(participant),
        control_period_s_(o.step_s * o.control_interval),
        motor_deadline_s_(o.motor_deadline_s > 0 ? o.motor_deadline_s : 5 * control_period_s_),
        sensors_(participant, hk::topics::kSensors, o.name,
                 hk::common::loop_writer_qos(control_period_s_)),
        pose_(participant, hk::topics::kPose, o.name, hk::common::state_writer_qos()),
        rejections_("hk-plant: " + o.name),
        motors_(
            participant, hk::topics::kMotors, o.name, hk::common::pinned_reader_qos(),
            [this](const hk::MotorFrame& f, char* reason, std::size_t size) {
              if (f.wire_version() != hk::WIRE_VERSION_CURRENT) {
                std::snprintf(reason, size, "wire_version %u, this plant speaks %u",
                              static_cast<unsigned>(f.wire_version()),
                              static_cast<unsigned>(hk::WIRE_VERSION_CURRENT));
                return false;
              }
              return hk::plant::check_motors(f.y().data(), f.y().size(), plant_.motors(), reason,
                                             size);
            },
            rejections_, "motor frame",
            static_cast<std::int64_t>(std::max(motor_deadline_s_, 1.0) * 1e9)),
        health_(participant, hk::topics::kHealth, o.name, hk::common::state_writer_qos()),
        x_(static_cast<std::size_t>(plant.sensors())) {
    frame_.robot(o.name);
    frame_.wire_version(hk::WIRE_VERSION_CURRENT);
    frame_.motor_count(static_cast<uint16_t>(plant.motors()));
    frame_.x().resize(x_.size());
    pose_sample_.robot(o.name);
    health_sample_.robot(o.name);
    health_sample_.daemon("plant");
    health_sample_.wire_version(hk::WIRE_VERSION_CURRENT);
    last_health_ns_ = hk::common::monotonic_ns();
  }

  const Counters& counters() const { return counters_; }
  double control_period_s() const { return control_period_s_; }

  void run_realtime() {
    hk::common::FixedRateLoop loop(1.0 / control_period_s_);
    const std::int64_t run_start = hk::common::monotonic_ns();
    std::int64_t last_motor_ns = hk::common::monotonic_ns();
    // Until the first motor frame the motors rest at the safe value; there is no deadline to miss
    // before a controller has answered at all (a plant started first is not a fault).
    bool safe = true;
    bool answered = false;
    while (!done()) {
      loop.wait_next();
      if (take_motors(nullptr)) {
        last_motor_ns = hk::common::monotonic_ns();
        if (!answered) {
          std::fprintf(stderr, "hk-plant: %s: first motor frame at frame %llu\n", name(),
                       static_cast<unsigned long long>(counters_.frames));
          answered = true;
          safe = false;
        } else if (safe) {
          std::fprintf(stderr, "hk-plant: %s: motor frames are back at frame %llu; resuming\n",
                       name(), static_cast<unsigned long long>(counters_.frames));
          safe = false;
        }
      } else if (!safe && (hk::common::monotonic_ns() - last_motor_ns) * 1e-9 > motor_deadline_s_) {
        plant_.set_safe_motors();
        safe = true;
        ++counters_.deadline_misses;
        std::fprintf(stderr,
                     "hk-plant: %s: no motor frame for %.3f s at frame %llu: motors to the safe "
                     "state (0)\n",
                     name(), motor_deadline_s_, static_cast<unsigned long long>(counters_.frames));
      }
      advance();
      publish();
      publish_pose();
      maybe_publish_health(&loop, safe);
    }
    counters_.run_s = (hk::common::monotonic_ns() - run_start) * 1e-9;
    std::fprintf(stderr, "hk-plant: %s: loop overruns %llu, wake-up latency p99 %.0f us\n", name(),
                 static_cast<unsigned long long>(loop.stats().overruns),
                 loop.stats().wakeup.quantile_us(0.99));
  }

  // Waits until `readers` readers of hk/sensors are matched; false on timeout or signal.
  bool wait_for_readers(int readers, double timeout_s) {
    const std::int64_t end =
        hk::common::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (sensors_.matched_readers() < readers) {
      if (hk::common::shutdown_requested() || hk::common::monotonic_ns() > end) {
        std::fprintf(stderr,
                     "hk-plant: %s: %d of %d hk/sensors readers matched after %.1f s: giving up\n",
                     name(), sensors_.matched_readers(), readers, timeout_s);
        return false;
      }
      timespec pause{0, 10000000};
      nanosleep(&pause, nullptr);
    }
    // Best-effort frames sent before the readers are ready for them are lost to them.
    std::this_thread::sleep_for(participant_.reader_settle_time());
    std::fprintf(stderr, "hk-plant: %s: %d hk/sensors readers matched\n", name(), readers);
    return true;
  }

  void run_lockstep() {
    const auto resend = std::chrono::nanoseconds(static_cast<long long>(options_.resend_s * 1e9));
    const std::int64_t run_start = hk::common::monotonic_ns();
    while (!done()) {
      const std::int64_t start = hk::common::monotonic_ns();  // round trip: sense, send, answer
      publish();
      const std::uint64_t waiting_for = frame_.seq();
      std::int64_t last_report = start;
      bool answered = false;
      while (!answered && !hk::common::shutdown_requested()) {
        if (motors_.wait(resend)) {
          answered = take_motors(&waiting_for);
          continue;
        }
        answered = take_motors(&waiting_for);
        if (answered) break;
        sensors_.write(frame_);  // the frame (or its answer) may have been lost: send it again
        ++counters_.resends;
        const std::int64_t now = hk::common::monotonic_ns();
        if (now - last_report > 5000000000LL) {
          std::fprintf(stderr, "hk-plant: %s: waiting %.0f s for the motor frame answering %llu\n",
                       name(), (now - start) * 1e-9, static_cast<unsigned long long>(waiting_for));
          last_report = now;
        }
      }
      if (!answered) break;
      counters_.round_trip.record(hk::common::monotonic_ns() - start);
      publish_pose();
      advance();
      maybe_publish_health(nullptr, false);
    }
    counters_.run_s = (hk::common::monotonic_ns() - run_start) * 1e-9;
  }

 private:
  const char* name() const { return options_.name.c_str(); }
  bool done() const {
    return hk::common::shutdown_requested() ||
           (options_.frames > 0 && counters_.frames >= options_.frames);
  }

  // Applies the newest valid motor frame for this robot (in lockstep: the one answering
  // `*answering`). Returns whether one was applied.
  bool take_motors(const std::uint64_t* answering) {
    // Admitted frames are valid and come from the pinned controller (PinnedReader).
    bool applied = false;
    while (motors_.take_next(motor_)) {
      if (answering != nullptr && motor_.seq() != *answering) continue;  // a stale answer
      ++counters_.motor_frames;
      applied = plant_.set_motors(motor_.y().data(), motor_.y().size()) ==
                    hk::plant::MotorStatus::kApplied ||
                applied;
    }
    counters_.rejected = motors_.counters().invalid;
    return applied;
  }

  // hk/health once a second: frames, rate, loop statistics (realtime), misses, rejected frames.
  void maybe_publish_health(const hk::common::FixedRateLoop* loop, bool safe) {
    const std::int64_t now = hk::common::monotonic_ns();
    if (now - last_health_ns_ < 1000000000LL) return;
    health_sample_.stamp_ns(hk::common::wall_clock_ns());
    health_sample_.steps(counters_.frames);
    health_sample_.rate_hz((counters_.frames - frames_at_last_health_) /
                           ((now - last_health_ns_) * 1e-9));
    health_sample_.deadline_misses(counters_.deadline_misses);
    health_sample_.rejected_frames(counters_.rejected);
    if (loop != nullptr) hk::common::fill_loop_health(loop->stats(), health_sample_);
    health_sample_.learning_frozen(false);
    rejections_.tick(now);
    hk::common::tick_fastdds_log(now);
    const auto c = motors_.counters();
    // More than one matched (authorised) writer of this robot's motor frames: a second
    // controller, whether it sends or not.
    const int controllers = c.matched_writers - 1;
    if (controllers > 0) {
      rejections_.event(
          now, "another controller",
          "%d other writer(s) of motor frames for robot %s: a second controller (this "
          "plant follows one)",
          controllers, options_.name.c_str());
    }
    char note[hk::REASON_MAX + 1];
    if (c.invalid > 0 && now - c.last_invalid_ns < 10'000'000'000LL) {
      std::snprintf(note, sizeof note, "rejecting motor frames: %.100s", c.last_invalid);
    } else if (c.other_writers > 0 || controllers > 0) {
      std::snprintf(note, sizeof note,
                    "%d other writers send motor frames for this robot (duplicate controllers?)",
                    std::max(c.other_writers, controllers));
    } else {
      std::snprintf(note, sizeof note, "%s",
                    safe ? "no motor frames: motors in the safe state" : "running");
    }
    health_sample_.note(note);
    health_.write(health_sample_);
    frames_at_last_health_ = counters_.frames;
    last_health_ns_ = now;
  }

  void advance() {
    for (int i = 0; i < options_.control_interval; ++i) plant_.step();
  }

  // Frame k carries seq k.
  void publish() {
    frame_.seq(counters_.frames);
    plant_.sense(x_.data());
    frame_.x().assign(x_.begin(), x_.end());
    frame_.sim_time_s(plant_.time_s());
    frame_.stamp_ns(hk::common::wall_clock_ns());
    sensors_.write(frame_);
    ++counters_.frames;
  }

  // Ground truth of the frame just published. In lockstep it goes out after the answer has come,
  // off the sensor-to-motor path.
  void publish_pose() {
    const hk::plant::Pose p = plant_.pose();
    pose_sample_.seq(frame_.seq());
    pose_sample_.sim_time_s(plant_.time_s());
    pose_sample_.stamp_ns(frame_.stamp_ns());
    pose_sample_.position_m(p.position_m);
    pose_sample_.orientation(p.orientation);
    pose_sample_.linear_velocity_m_s(p.linear_velocity_m_s);
    pose_sample_.angular_velocity_rad_s(p.angular_velocity_rad_s);
    pose_.write(pose_sample_);
  }

  const Options& options_;
  hk::plant::Plant& plant_;
  const DdsParticipant& participant_;
  double control_period_s_;
  double motor_deadline_s_;
  SensorWriter sensors_;
  PoseWriter pose_;
  hk::common::RateLimitedLog rejections_;
  MotorReader motors_;
  hk::common::TopicWriter<hk::DaemonHealth, hk::DaemonHealthPubSubType> health_;
  hk::DaemonHealth health_sample_;
  std::int64_t last_health_ns_ = 0;
  std::uint64_t frames_at_last_health_ = 0;
  std::vector<double> x_;
  hk::SensorFrame frame_;
  hk::MotorFrame motor_;
  hk::PlantPose pose_sample_;
  Counters counters_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "hk-plant: a simulated robot (ODE) as a DDS daemon. Publishes hk/sensors and hk/pose for "
      "robot NAME and applies the hk/motors frames addressed to it.",
      "hk-plant"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  // A flag given twice: the last one counts (an environment file can override a unit's default).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--robot", o.robot, "wheeled (two-wheeled robot) or sphere (spherical robot)")
      ->check(CLI::IsMember({"wheeled", "sphere"}))
      ->capture_default_str();
  app.add_option("--sensors", o.sensors,
                 "sensor set: wheel (wheeled robot; the default there), axis (sphere, the body "
                 "z axis in world coordinates; the default there), vertical (sphere, the body "
                 "axes projected on the world z axis: Exp. IV) or ir (sphere, six infra-red "
                 "sensors)")
      ->check(CLI::IsMember({"wheel", "axis", "vertical", "ir"}));
  app.add_option("--env", o.env, "flat ground or the paraboloid basin")
      ->check(CLI::IsMember({"flat", "basin"}))
      ->capture_default_str();
  app.add_option("--name", o.name,
                 "robot name: the key of every sample ([A-Za-z0-9_-], 1 to 31 characters)")
      ->check([](const std::string& s) { return hk::common::robot_name_problem(s); })
      ->capture_default_str();
  app.add_option("--mode", o.mode,
                 "realtime (fixed-rate loop) or lockstep (wait for each answer; as fast as "
                 "possible, deterministic)")
      ->check(CLI::IsMember({"realtime", "lockstep"}))
      ->capture_default_str();
  app.add_option("--step", o.step_s, "physics step in seconds")
      ->check(CLI::Range(1e-4, 0.05))
      ->capture_default_str();
  app.add_option("--control-interval", o.control_interval,
                 "physics steps per sensor frame (2 with a 0.01 s step: 50 Hz, the paper's rate)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--noise", o.noise, "amplitude of uniform sensor noise U(-a, a)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the sensor noise")->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", o.profile, hk::common::kProfileOptionHelp)->capture_default_str();
  app.add_option("--motor-deadline", o.motor_deadline_s,
                 "realtime: seconds without a motor frame before the safe state (0: five "
                 "control periods)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--resend", o.resend_s,
                 "lockstep: seconds before an unanswered sensor frame is sent again")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  app.add_option("--frames", o.frames, "stop after this many sensor frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--wait-readers", o.wait_readers,
                 "before the first frame, wait until this many hk/sensors readers are matched "
                 "(e.g. 2: the controller and a monitor that must see every frame)")
      ->check(CLI::Range(0, 64));
  app.add_option("--wait-readers-timeout", o.wait_readers_timeout_s,
                 "give up waiting for --wait-readers after this many seconds (exit 1)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stats-json", o.stats_json,
                 "write the run's figures (frames, rates, round trips, CPU time) as JSON at exit");
  app.add_flag("--realtime-priority", o.realtime_priority,
               "realtime: ask for SCHED_FIFO and locked memory (says whether it got them)");
  std::string config_path;
  hk::common::add_config_option(app, config_path);
  if (const int status = hk::common::parse_command_line(app, argc, argv); status >= 0) {
    return status;
  }
  if (o.sensors.empty()) o.sensors = o.robot == "wheeled" ? "wheel" : "axis";

  hk::common::install_shutdown_handlers();
  try {
    hk::plant::PlantConfig config;
    config.robot = hk::plant::parse_robot(o.robot);
    config.sensors = hk::plant::parse_sensor_set(o.sensors);
    config.environment = hk::plant::parse_environment(o.env);
    config.step_s = o.step_s;
    config.sensor_noise = o.noise;
    config.seed = o.seed;
    hk::plant::Plant plant(config);
    DdsParticipant participant(o.domain, o.profile, "hk-plant/" + o.name, "plant", o.name);
    PlantNode node(o, plant, participant);
    std::fprintf(
        stderr,
        "hk-plant: %s: %s robot, %s sensors (%d), %s, %s mode, %.0f Hz control, domain %d, "
        "profile %s\n",
        o.name.c_str(), o.robot.c_str(), o.sensors.c_str(), plant.sensors(), o.env.c_str(),
        o.mode.c_str(), 1.0 / node.control_period_s(), o.domain,
        participant.profile_path().c_str());
    if (o.wait_readers > 0 && !node.wait_for_readers(o.wait_readers, o.wait_readers_timeout_s)) {
      return 1;
    }
    if (o.mode == "realtime") {
      if (o.realtime_priority) {
        std::fprintf(stderr, "hk-plant: %s: %s\n", o.name.c_str(),
                     hk::common::request_realtime(80, true).message.c_str());
      }
      node.run_realtime();
    } else {
      node.run_lockstep();
    }
    const Counters& c = node.counters();
    std::fprintf(stderr,
                 "hk-plant: %s: stopped%s: %llu frames, %llu motor frames, %llu rejected, %llu "
                 "deadline misses, %llu resends, %.2f s simulated\n",
                 o.name.c_str(), hk::common::shutdown_requested() ? " on signal" : "",
                 static_cast<unsigned long long>(c.frames),
                 static_cast<unsigned long long>(c.motor_frames),
                 static_cast<unsigned long long>(c.rejected),
                 static_cast<unsigned long long>(c.deadline_misses),
                 static_cast<unsigned long long>(c.resends), plant.time_s());
    if (!o.stats_json.empty()) {
      const nlohmann::json stats = {{"name", o.name},
                                    {"mode", o.mode},
                                    {"robot", o.robot},
                                    {"sensors", o.sensors},
                                    {"env", o.env},
                                    {"frames", c.frames},
                                    {"motor_frames", c.motor_frames},
                                    {"rejected", c.rejected},
                                    {"deadline_misses", c.deadline_misses},
                                    {"resends", c.resends},
                                    {"simulated_s", plant.time_s()},
                                    {"wall_s", c.run_s},
                                    {"frames_per_s", c.run_s > 0 ? c.frames / c.run_s : 0.0},
                                    {"round_trip_p50_us", c.round_trip.quantile_us(0.5)},
                                    {"round_trip_p99_us", c.round_trip.quantile_us(0.99)},
                                    {"cpu_s", hk::common::cpu_seconds()}};
      hk::common::write_file_atomically(o.stats_json, stats.dump(2) + "\n");
    }
    // A best-effort reader drops the samples it has not taken yet when the writer's participant
    // goes away: across hosts the monitor lost the last one or two frames of a lockstep run.
    // Linger so that every reader takes them first.
    std::this_thread::sleep_for(kLingerBeforeLeaving);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-plant: %s\n", e.what());
    return 1;
  }
  return 0;
}
