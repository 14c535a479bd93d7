// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-controller's node: the homeokinetic controllers of one robot or a fleet (--robots) between
// their DDS topics. One sensor reader and one motor writer serve every robot (keyed instances, a
// DDS partition per robot: fleet_reader.hpp); each robot is a ControllerRobot, with its own
// learning state, parameters, checkpoints and telemetry. run() is the real-time loop: read (each
// robot's newest sensor frame in realtime mode, every frame in lockstep; the parameter requests
// handed over) -> update (ControllerRobot::update) -> write (the motor frames). It does nothing
// else: state, health, statuses, CSV records and log lines go to each robot's
// ControllerTelemetry, checkpoints to the node's CheckpointWriter, and after warm-up (a robot's
// first frame, which starts its controller) it does not allocate.
//
//   lockstep  every new sensor frame is answered at once; a repeated frame (the plant re-sent it)
//             gets the same answer again, without learning twice
//   realtime  a fixed-rate loop at rate_hz: each tick answers each robot's newest frame, if new;
//             the ticks fall half a period after the plant's frames arrive (set at the first
//             frames, and again after five periods without any)
// No sensor frame of a robot for the sensor deadline: its learning freezes (the state is kept);
// when frames return, the first one only acts (no learning across the gap). A plant restart (seq
// going back) is handled the same way. Bad frames (wrong n or m, NaN/Inf, |x| > max_abs_sensor,
// another wire version) are rejected and counted per robot by the reader. The learnt state is
// checkpointed every checkpoint_every steps and at the end; a start resumes from it unless
// `fresh`. A fleet's robot i has its checkpoint at checkpoint_dir/NAME.json; one thread writes
// every robot's (checkpoint_writer.hpp).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/daemon_telemetry.hpp"
#include "hk/common/daemon_wait_set.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/fleet_reader.hpp"
#include "hk/common/latency_histogram.hpp"
#include "hk/common/reader_gate.hpp"
#include "hk/common/robot_roster.hpp"
#include "hk/common/tick_phase.hpp"
#include "hk/node/controller_node_config.hpp"
#include "hk/node/controller_robot.hpp"
#include "loopPubSubTypes.h"

namespace hk::node {

class ControllerNode {
 public:
  // One robot, config.name.
  ControllerNode(const ControllerNodeConfig& config, hk::common::DdsParticipant& participant);
  // The robots of `roster`; each gets `config` with its own name and, with a checkpoint
  // directory, its own checkpoint file.
  ControllerNode(const ControllerNodeConfig& config, const hk::common::RobotRoster& roster,
                 hk::common::DdsParticipant& participant);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  // The loop, until a signal, `steps` answers of every robot or the idle exit of every robot;
  // then the final checkpoints and the exit linger (DdsParticipant::exit_linger()).
  void run();

  // After run(): the run's figures (--stats-json) and its summary.
  nlohmann::json stats() const;
  void log_summary() const;
  bool final_checkpoint_failed() const;

  // For tests: called on the loop's thread after every answered step of robot 0, with the step.
  void set_step_observer(std::function<void(std::uint64_t)> observer) {
    robots_.front()->set_step_observer(std::move(observer));
  }

 private:
  using SensorReader = hk::common::FleetReader<hk::SensorFrame, hk::SensorFramePubSubType>;
  void read_and_update(hk::common::FixedRateLoop* loop);
  void update(int robot, const hk::SensorFrame& frame);
  std::int64_t next_duty_ns() const;  // lockstep: when the loop must wake without a frame
  bool idle(std::int64_t now_ns) const;
  void linger();
  bool done() const;
  void stop_telemetry();
  void follow_phase(hk::common::FixedRateLoop& loop);
  // A line of the daemon (the fleet's, or the single robot's).
  void log(hk::common::LogLevel level, const char* format, ...)
      __attribute__((format(printf, 3, 4)));
  int robots() const { return static_cast<int>(robots_.size()); }

  const hk::common::RobotRoster roster_;
  std::vector<ControllerNodeConfig> configs_;  // one per robot (its name, its checkpoint)
  const ControllerNodeConfig& config_;         // the first: what all share
  double sensor_deadline_s_;
  // A fleet's telemetry thread, which all its robots share, and its log ("fleet of N"; the
  // shared reader's, with each robot's bursts apart). A single robot has a thread of its own.
  // Declared before the robots, which it outlives.
  std::unique_ptr<hk::common::DaemonTelemetry> fleet_log_;
  std::unique_ptr<hk::controller::CheckpointWriter> checkpoints_;  // outlives the robots
  std::vector<std::unique_ptr<ControllerRobot>> robots_;
  std::unique_ptr<SensorReader> sensors_;
  hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType> motors_;
  const hk::common::WriterPartitions& writer_table_;  // the participant's, for --stats-json
  hk::common::ReaderGate reader_gate_;
  hk::common::DaemonWaitSet wait_set_;  // lockstep: the sensor frames, and the shutdown
  hk::SensorFrame frame_;

  std::int64_t run_start_ns_ = 0;
  bool gate_logged_ = false;
  hk::common::LatencyHistogram wakeup_;
  hk::common::LatencyHistogram loop_work_;  // realtime: a tick's wake-up to the end of its pass
  std::int64_t woke_ns_ = 0;
  std::uint64_t overruns_ = 0;
  double run_s_ = 0;
  // Realtime: the loop's ticks keep clear of the plants' frames' arrivals (tick_phase.hpp).
  hk::common::TickPhase tick_phase_;
  std::uint64_t rephases_ = 0;
};

}  // namespace hk::node
