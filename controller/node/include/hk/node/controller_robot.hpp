// SPDX-License-Identifier: Apache-2.0
#pragma once
// One robot of hk-controller's node (controller_node.hpp): its homeokinetic controller, its frame
// session, its parameter requests, its checkpoints and its telemetry (ControllerTelemetry: its
// own hk/state, hk/param_status, hk/params and hk/health endpoints in its own partition, and its
// own thread; a fleet's robots share one, and one checkpoint thread). The node's loop hands it the
// admitted sensor frames of this robot; update() is the robot's read -> update of one frame
// (FrameSession decides: learn, repeat the last answer, or act without learning; due requests
// apply; the step), and the node writes the answer. Nothing one robot does reaches another: a fleet
// is many of these beside one loop. Real-time safe after warm-up (the first frame, which starts the
// controller).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/common/event_times.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/controller/checkpoint_writer.hpp"
#include "hk/controller/frame_session.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/node/controller_node_config.hpp"
#include "hk/node/controller_telemetry.hpp"
#include "loopPubSubTypes.h"

namespace hk::node {

class ControllerRobot {
 public:
  // `config.name` is this robot; `counters` gives its sensor reader's counters (thread-safe;
  // called from start_telemetry() on). `shared_thread`: its fleet's telemetry thread
  // (ControllerTelemetry), or nullptr for a thread of its own. `checkpoints`: the node's
  // checkpoint thread, which outlives the robot; required when config.checkpoint is set.
  ControllerRobot(const ControllerNodeConfig& config, hk::common::DdsParticipant& participant,
                  std::function<hk::common::PinnedReaderCounters()> counters,
                  hk::common::DaemonTelemetry* shared_thread = nullptr,
                  hk::controller::CheckpointWriter* checkpoints = nullptr);
  // Once the sensor reader exists: the telemetry thread starts (a thread of its own).
  void start_telemetry() { telemetry_.start(); }
  ControllerTelemetry& telemetry() { return telemetry_; }
  hk::common::RateLimitedLog& rejections() { return telemetry_.rejections(); }
  ~ControllerRobot();
  ControllerRobot(const ControllerRobot&) = delete;
  ControllerRobot& operator=(const ControllerRobot&) = delete;

  // The loop starts at `now_ns` (the sensor deadline and the waiting lines count from here).
  void start(std::int64_t now_ns) {
    run_start_ns_ = last_health_ns_ = now_ns;
    session_.start(now_ns);
  }
  enum class Answer { kNone, kNew, kRepeat };
  // One admitted frame of this robot at `now_ns`: kNew or kRepeat when answer() is to be written.
  Answer update(const hk::SensorFrame& frame, std::int64_t now_ns);
  hk::MotorFrame& answer() { return answer_; }
  // After a kNew answer has been written: the step's records, state and checkpoint.
  void after_answer();
  // The frame's check for the reader's listener: the n and m latched so far (0: not yet).
  int latched_sensors() const { return latched_sensors_.load(); }
  int latched_motors() const { return latched_motors_.load(); }
  // Requests handed over by the telemetry thread, a few a pass.
  void take_parameter_requests();
  // The sensor deadline, the "still waiting" line and, once a second, health.
  void periodic(const hk::common::FixedRateLoop* loop, std::int64_t now_ns);
  // Lockstep: when the loop must wake without a frame for this robot.
  std::int64_t next_duty_ns() const;
  void end_of_pass() { telemetry_.end_of_pass(); }
  bool idle_for(double seconds, std::int64_t now_ns) const {
    return session_.idle_for(seconds, now_ns);
  }
  bool has_answer_to(std::uint64_t seq) const {
    return session_.has_answer() && seq == session_.last_seq();
  }
  void count_repeat(std::uint64_t seq, std::int64_t now_ns) { session_.on_frame(seq, now_ns); }
  std::uint64_t answers() const { return answers_; }

  void save_checkpoint_now();
  bool final_checkpoint_failed() const { return final_checkpoint_failed_; }
  void stop_telemetry(std::chrono::nanoseconds acknowledgments = std::chrono::seconds(1)) {
    telemetry_.stop(acknowledgments);
  }
  nlohmann::json stats() const;
  void log_summary() const;

  // For tests: called on the loop's thread after every answered step, with the step.
  void set_step_observer(std::function<void(std::uint64_t)> observer) {
    step_observer_ = std::move(observer);
  }

 private:
  void start_controller(const hk::SensorFrame& frame);
  void prepare_for(int sensors, int motors);  // sizes what depends on n and m
  void resume_from_checkpoint();

  const ControllerNodeConfig& config_;
  double sensor_deadline_s_;
  std::atomic<int> latched_sensors_, latched_motors_;  // checked by the reader's listener
  std::function<hk::common::PinnedReaderCounters()> counters_;
  ControllerTelemetry telemetry_;
  std::unique_ptr<hk::controller::HomeokineticController> controller_;
  hk::controller::CheckpointWriter* checkpoints_ = nullptr;  // the node's; null without a file
  int checkpoint_slot_ = -1;
  hk::controller::FrameSession session_;
  hk::controller::ParameterRequests requests_;
  std::vector<hk::controller::RequestStatus> statuses_;  // reserved
  hk::controller::ParameterRequest request_;             // values reserved
  hk::MotorFrame answer_;
  Eigen::VectorXd x_, y_;
  std::function<void(std::uint64_t)> step_observer_;

  std::uint64_t answered_step_ = 0;  // the step of the newest kNew answer
  std::int64_t run_start_ns_ = 0, last_health_ns_ = 0, last_waiting_log_ns_ = 0;
  bool final_checkpoint_failed_ = false;
  std::uint64_t answers_ = 0, resumes_ = 0, plant_restarts_ = 0, waiting_reports_ = 0;
  hk::common::EventTimes frozen_at_, resumed_at_;  // learning frozen on a sensor gap, resumed
  std::int64_t resumed_from_step_ = -1;            // the checkpoint's step, -1: started afresh
  int orphans_removed_ = 0;
};

}  // namespace hk::node
