// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-plant's node: simulated robots (hk::plant::Plant), one or a fleet (--robots), between their
// DDS topics. Each robot is its own ODE world; one loop steps them all. The loop reads the motor
// frames of each robot's pinned controller, steps the physics and writes the sensor frames; the
// poses, log lines and health go to a telemetry thread (DaemonTelemetry), which writes them.
// One writer per topic and one motor reader serve the whole fleet (keyed instances, one DDS
// partition per robot: fleet_reader.hpp), and one participant the daemon.
//
//   realtime  a fixed-rate loop at the control rate: each robot's newest motor frame in, physics
//             steps, sensors out. A robot without a motor frame for longer than
//             motor_deadline_s: its motors go to zero (the safe state), logged once, until its
//             frames return; the other robots go on. Before the first motor frames it says every
//             10 s which robots still wait for their controller.
//   lockstep  publish frame k of every robot, wait for the motor frames answering k, step,
//             repeat: as fast as the machine allows, deterministic for a given seed. A lost
//             frame is re-published every resend_s seconds; the wait is reported every 5 s, and
//             a robot without its answer for answer_timeout_s leaves the run (gave_up(): the
//             daemon exits 1), named with its missing controller; the others go on.
// Bad motor frames (wrong length, NaN/Inf, another wire version) are rejected and counted per
// robot by the fleet reader, never applied; one robot's never reach another.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/daemon_options.hpp"
#include "hk/common/daemon_telemetry.hpp"
#include "hk/common/daemon_wait_set.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/event_times.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/fleet_reader.hpp"
#include "hk/common/handoff_queue.hpp"
#include "hk/common/health_publisher.hpp"
#include "hk/common/latency_histogram.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_roster.hpp"
#include "hk/node/plant_node_config.hpp"
#include "hk/plant/motor_watchdog.hpp"
#include "hk/plant/plant.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"

namespace hk::node {

class PlantNode {
 public:
  // `plants[i]` is the robot roster.name(i); all of one configuration (their seeds may differ).
  PlantNode(const PlantNodeConfig& config, const hk::common::RobotRoster& roster,
            std::vector<std::unique_ptr<hk::plant::Plant>>& plants,
            hk::common::DdsParticipant& participant);
  ~PlantNode();

  double control_period_s() const { return control_period_s_; }
  // --wait-readers: false when they did not come within the timeout (or on a signal).
  bool wait_for_readers();
  // The loop of the configured mode, then the exit linger (DdsParticipant::exit_linger()).
  void run();
  bool gave_up() const { return gave_up_; }
  nlohmann::json stats() const;
  void log_summary() const;

 private:
  // One robot of the fleet: its world, its frame, its motor deadline and its figures.
  struct Robot {
    Robot(hk::plant::Plant& p, const std::string& name, std::int64_t deadline_ns);
    hk::plant::Plant& plant;
    const std::string& name;
    hk::plant::MotorWatchdog watchdog;  // realtime: the motor deadline and the safe state
    std::vector<double> x;
    hk::SensorFrame frame;
    bool answered = false;  // lockstep: the current frame's answer has been applied
    bool retired = false;   // lockstep: left the run without its answer (--answer-timeout)
    std::uint64_t dropped_answers = 0;  // lockstep: answers after its own, or after it retired
    std::uint64_t motor_frames = 0;
    hk::common::EventTimes safe_at, resumed_at;  // realtime: safe state entered, left
    std::int64_t first_answer_frame = -1;        // realtime: the frame of the first motor frame
  };
  struct RobotHealth {
    hk::common::HealthFigures figures;
    bool safe = false;
  };
  struct PlantHealth {
    std::vector<RobotHealth> robots;
  };
  using MotorReader = hk::common::FleetReader<hk::MotorFrame, hk::MotorFramePubSubType>;

  void run_realtime();
  void run_lockstep();
  void watch(Robot& r, bool got_frame, std::int64_t now);
  bool take_motors(int robot, const std::uint64_t* answering);
  void advance(Robot& r);
  void publish(Robot& r);
  void post_pose(const Robot& r);
  void write_poses();
  void post_health(const hk::common::FixedRateLoop* loop);
  void publish_health(std::int64_t now_ns);
  bool done() const;
  int robots() const { return static_cast<int>(robots_.size()); }
  hk::common::PinnedReaderCounters motor_counters(int robot) const {
    return motors_.counters(robot);
  }

  const PlantNodeConfig& config_;
  const hk::common::RobotRoster& roster_;
  hk::common::DdsParticipant& participant_;
  double control_period_s_;
  double motor_deadline_s_;
  hk::common::DaemonTelemetry telemetry_;
  std::vector<Robot> robots_;
  hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> sensors_;
  hk::common::TopicWriter<hk::PlantPose, hk::PlantPosePubSubType> pose_;
  MotorReader motors_;
  hk::common::HealthPublisher health_;
  hk::common::DaemonWaitSet wait_set_;  // lockstep: the motor frames, and the shutdown
  hk::common::HealthMailbox<PlantHealth> health_in_;
  PlantHealth health_out_;  // the loop's figures, handed over once a second
  static constexpr std::size_t kPosesPerRobot = 64;
  hk::common::HandoffQueue<hk::PlantPose> poses_;  // filled in place by the loop
  hk::PlantPose pose_out_;                         // the telemetry thread's copy
  std::int64_t last_health_ns_ = 0;
  hk::MotorFrame motor_;

  double run_s_ = 0;                         // wall time of the loop
  hk::common::LatencyHistogram round_trip_;  // lockstep: frames published -> their answers applied
  hk::common::LatencyHistogram wakeup_;      // realtime: the loop's wake-ups after their deadline
  hk::common::LatencyHistogram loop_work_;   // realtime: a tick's wake-up to its writes done
  std::uint64_t overruns_ = 0;
  bool gave_up_ = false;  // lockstep: --answer-timeout passed without an answer
  std::uint64_t frames_ = 0, resends_ = 0, waiting_reports_ = 0;
  std::atomic<int> most_other_controllers_{0};  // the telemetry thread's, read at the end
};

}  // namespace hk::node
