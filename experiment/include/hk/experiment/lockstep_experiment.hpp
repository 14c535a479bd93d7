// SPDX-License-Identifier: Apache-2.0
#pragma once
// One of the paper's experiments in one process, with no DDS: the plant, the controller and the
// monitor libraries driven in the order the daemons follow in lockstep, so that the records are
// the ones the distributed run writes (tests/integration/experiment_identity_test.sh compares
// them). One frame k:
//   plant      x_k = sense() (noise included), t_k = simulated time        (hk-plant: publish)
//   monitor    sensors(k, t_k, x_k)
//   controller the requests due at this step, then y_k = step(x_k)        (hk-controller: update)
//   monitor    motors(k, y_k); every state_every steps state(step, k, ...)
//   plant      set_motors(y_k); the pose of frame k; control_interval physics steps
// With a replay (the snakes' babbling control), the plant is sent motor j's recorded series
// shifted by replay_offset[j] frames (circularly) instead of the controller's y_k, and the
// controller's model learns from what was sent (HomeokineticController::sent_instead()): each
// motor keeps the learnt run's amplitude and spectrum, and loses its coordination with the others.
// The controller is made at the first frame with n from the plant's sensors and m from its motors
// (the daemon's start from its first sensor frame); the schedule's requests are handled before it
// exists, so they are held and released at its start, as the daemon does with requests that come
// before the first frame. A request the controller refuses stops the run (ScheduleRefused): a
// scenario whose schedule does not apply is not the experiment it names.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/monitor/robot_monitor.hpp"
#include "hk/plant/plant.hpp"

namespace hk::experiment {

struct ExperimentConfig {
  std::string robot = "robot";  // the records' folder name (a robot name)
  std::string out = "out/experiments";
  std::uint64_t frames = 1000;
  hk::plant::PlantConfig plant;
  int control_interval = 2;  // physics steps per frame
  hk::controller::ControllerParams controller;
  std::uint64_t state_every = 5;  // a ControllerState every this many steps (0: never)
  hk::monitor::AnalysisSettings analysis;
  double max_hz = 10.0;
  std::vector<hk::controller::ParameterRequest> schedule;  // in order of arrival
  // Rows of motor values (frames x m, each in [-1, 1]) sent instead of the controller's; empty:
  // none. replay_offset: per motor, the frame of the replay sent at frame 0.
  Eigen::MatrixXd replay;
  std::vector<std::size_t> replay_offset;
};

// Motor j's offset: j x rows / motors frames, the motors spread evenly over the recording.
std::vector<std::size_t> spread_offsets(std::size_t rows, int motors);

struct ScheduleRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class LockstepExperiment {
 public:
  // Throws std::invalid_argument for a bad plant configuration or a replay that does not fit the
  // plant (columns, the number of offsets, values) or comes with controller learning on, what
  // RobotMonitor throws for the records, ScheduleRefused for a request refused on arrival.
  explicit LockstepExperiment(const ExperimentConfig& config);
  ~LockstepExperiment();

  // One frame (see above). Throws ScheduleRefused when a request due now is refused.
  void step();
  // Every remaining frame, then the records are flushed.
  void run();
  std::uint64_t frames() const { return frames_; }
  bool done() const { return frames_ >= config_.frames; }

  const hk::plant::Plant& plant() const { return plant_; }
  hk::monitor::RobotMonitor& monitor() { return monitor_; }

 private:
  void start_controller();
  void check(const std::vector<hk::controller::RequestStatus>& statuses) const;
  void post_state(std::uint64_t step, std::uint64_t seq);

  ExperimentConfig config_;
  hk::plant::Plant plant_;
  hk::monitor::RobotMonitor monitor_;
  std::unique_ptr<hk::controller::HomeokineticController> controller_;
  hk::controller::ParameterRequests requests_;
  std::vector<hk::controller::RequestStatus> statuses_;
  Eigen::VectorXd x_, y_;
  std::vector<double> a_, c_;  // A and C row-major, as hk/state carries them
  std::uint64_t frames_ = 0;
};

}  // namespace hk::experiment
