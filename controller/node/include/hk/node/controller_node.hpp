// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-controller's node: the homeokinetic controller of one robot between its DDS topics.
// run() is the real-time loop: read (the newest sensor frame in realtime mode, every frame in
// lockstep; the parameter requests handed over) -> update (FrameSession decides: learn, repeat
// the last answer, or act without learning; due requests apply; the step) -> write (the motor
// frame, and the records handed to the telemetry thread). It does nothing else: state, health,
// statuses, CSV records and log lines go to ControllerTelemetry, checkpoints to
// CheckpointWriter, and after warm-up (the first frame, which starts the controller) it does not
// allocate.
//
//   lockstep  every new sensor frame is answered at once; a repeated frame (the plant re-sent it)
//             gets the same answer again, without learning twice
//   realtime  a fixed-rate loop at rate_hz: each tick answers the newest frame, if it is new
// No sensor frame for the sensor deadline: learning freezes (the state is kept); when frames
// return, the first one only acts (no learning across the gap). A plant restart (seq going back)
// is handled the same way. Bad frames (wrong n or m, NaN/Inf, |x| > max_abs_sensor, another wire
// version) are rejected and counted by the pinned reader. The learnt state is checkpointed every
// checkpoint_every steps and at the end; a start resumes from it unless `fresh`.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/daemon_wait_set.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/event_times.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/reader_gate.hpp"
#include "hk/controller/checkpoint_writer.hpp"
#include "hk/controller/frame_session.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/node/controller_node_config.hpp"
#include "hk/node/controller_telemetry.hpp"
#include "loopPubSubTypes.h"

namespace hk::node {

class ControllerNode {
 public:
  ControllerNode(const ControllerNodeConfig& config, hk::common::DdsParticipant& participant);
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  // The loop, until a signal, `steps` answers or the idle exit; then the final checkpoint and
  // the exit linger (DdsParticipant::exit_linger()).
  void run();

  // After run(): the run's figures (--stats-json) and its one-line summary.
  nlohmann::json stats() const;
  void log_summary() const;
  bool final_checkpoint_failed() const { return final_checkpoint_failed_; }

  // For tests: called on the loop's thread after every answered step, with the step.
  void set_step_observer(std::function<void(std::uint64_t)> observer) {
    step_observer_ = std::move(observer);
  }

 private:
  void read_and_update(hk::common::FixedRateLoop* loop);
  void update(const hk::SensorFrame& frame);
  void start_controller(const hk::SensorFrame& frame);
  void prepare_for(int sensors, int motors);  // sizes what depends on n and m
  void take_parameter_requests();
  void resume_from_checkpoint();
  void periodic(const hk::common::FixedRateLoop* loop, std::int64_t now_ns);
  std::int64_t next_duty_ns() const;  // lockstep: when the loop must wake without a frame
  void linger();
  void save_checkpoint_now();
  bool done() const;

  const ControllerNodeConfig& config_;
  double sensor_deadline_s_;
  std::atomic<int> latched_sensors_, latched_motors_;  // checked by the reader's listener
  ControllerTelemetry telemetry_;
  SensorReader sensors_;
  hk::common::TopicWriter<hk::MotorFrame, hk::MotorFramePubSubType> motors_;
  std::unique_ptr<hk::controller::HomeokineticController> controller_;
  std::unique_ptr<hk::controller::CheckpointWriter> checkpoints_;
  hk::controller::FrameSession session_;
  hk::controller::ParameterRequests requests_;
  hk::common::ReaderGate reader_gate_;
  hk::common::DaemonWaitSet wait_set_;  // lockstep: the sensor frames, and the shutdown
  std::vector<hk::controller::RequestStatus> statuses_;  // reserved
  hk::controller::ParameterRequest request_;             // values reserved
  hk::SensorFrame frame_;
  hk::MotorFrame answer_;
  Eigen::VectorXd x_, y_;
  std::function<void(std::uint64_t)> step_observer_;

  std::int64_t run_start_ns_ = 0, last_health_ns_ = 0, last_waiting_log_ns_ = 0;
  bool gate_logged_ = false, final_checkpoint_failed_ = false;
  std::uint64_t answers_ = 0, resumes_ = 0, plant_restarts_ = 0, waiting_reports_ = 0;
  hk::common::EventTimes frozen_at_, resumed_at_;  // learning frozen on a sensor gap, resumed
  std::int64_t resumed_from_step_ = -1;            // the checkpoint's step, -1: started afresh
  int orphans_removed_ = 0;
  hk::common::LatencyHistogram wakeup_;
  hk::common::LatencyHistogram loop_work_;  // realtime: a tick's wake-up to the end of its pass
  std::int64_t woke_ns_ = 0;
  std::uint64_t overruns_ = 0;
  double run_s_ = 0;
};

}  // namespace hk::node
