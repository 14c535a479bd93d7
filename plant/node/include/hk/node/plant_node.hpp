// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-plant's node: a simulated robot (hk::plant::Plant) between its DDS topics. The loop reads
// the motor frames of the pinned controller, steps the physics and writes the sensor frame; the
// pose, log lines and health go to a telemetry thread (DaemonTelemetry), which writes them.
//
//   realtime  a fixed-rate loop at the control rate: newest motor frame in, physics steps,
//             sensors out. No motor frame for longer than motor_deadline_s: motors go to zero
//             (the safe state), logged once, until frames return. Before the first motor frame
//             it says every 10 s that it is still waiting for the controller.
//   lockstep  publish frame k, wait for the motor frame answering k, step, repeat: as fast as
//             the machine allows, deterministic for a given seed. A lost frame is re-published
//             every resend_s seconds; the wait is reported every 5 s, and after
//             answer_timeout_s without the answer the run ends (gave_up(): the daemon exits 1),
//             naming the robot whose controller is missing.
// Bad motor frames (wrong length, NaN/Inf, another wire version) are rejected and counted by the
// pinned reader, never applied.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/daemon_options.hpp"
#include "hk/common/daemon_telemetry.hpp"
#include "hk/common/daemon_wait_set.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/event_times.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/handoff_queue.hpp"
#include "hk/common/health_publisher.hpp"
#include "hk/common/latency_histogram.hpp"
#include "hk/common/pinned_reader.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/node/plant_node_config.hpp"
#include "hk/plant/motor_watchdog.hpp"
#include "hk/plant/plant.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"

namespace hk::node {

class PlantNode {
 public:
  PlantNode(const PlantNodeConfig& config, hk::plant::Plant& plant,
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
  struct PlantHealth {
    hk::common::HealthFigures figures;
    bool safe = false;
  };
  void run_realtime();
  void run_lockstep();
  bool take_motors(const std::uint64_t* answering);
  void advance();
  void publish();
  void post_pose();
  void write_poses();
  void post_health(const hk::common::FixedRateLoop* loop, bool safe);
  void publish_health(std::int64_t now_ns);
  bool done() const;

  const PlantNodeConfig& config_;
  hk::plant::Plant& plant_;
  hk::common::DdsParticipant& participant_;
  double control_period_s_;
  double motor_deadline_s_;
  hk::common::DaemonTelemetry telemetry_;
  hk::common::TopicWriter<hk::SensorFrame, hk::SensorFramePubSubType> sensors_;
  hk::common::TopicWriter<hk::PlantPose, hk::PlantPosePubSubType> pose_;
  hk::common::PinnedReader<hk::MotorFrame, hk::MotorFramePubSubType> motors_;
  hk::common::HealthPublisher health_;
  hk::plant::MotorWatchdog watchdog_;   // realtime: the motor deadline and the safe state
  hk::common::DaemonWaitSet wait_set_;  // lockstep: the motor frames, and the shutdown
  hk::common::HealthMailbox<PlantHealth> health_in_;
  static constexpr std::size_t kPoses = 64;
  hk::common::HandoffQueue<hk::PlantPose> poses_;  // filled in place by the loop
  hk::PlantPose pose_out_;                         // the telemetry thread's copy
  std::int64_t last_health_ns_ = 0;
  std::vector<double> x_;
  hk::SensorFrame frame_;
  hk::MotorFrame motor_;

  double run_s_ = 0;                         // wall time of the loop
  hk::common::LatencyHistogram round_trip_;  // lockstep: frame published -> its answer applied
  hk::common::LatencyHistogram wakeup_;      // realtime: the loop's wake-ups after their deadline
  hk::common::LatencyHistogram loop_work_;   // realtime: a tick's wake-up to its writes done
  std::uint64_t overruns_ = 0;
  bool gave_up_ = false;  // lockstep: --answer-timeout passed without an answer
  std::uint64_t frames_ = 0, motor_frames_ = 0, resends_ = 0, waiting_reports_ = 0;
  hk::common::EventTimes safe_at_, resumed_at_;  // realtime: safe state entered, left
  std::int64_t first_answer_frame_ = -1;         // realtime: the frame of the first motor frame
  std::atomic<int> most_other_controllers_{0};   // the telemetry thread's, read at the end
};

}  // namespace hk::node
