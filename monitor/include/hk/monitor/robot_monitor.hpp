// SPDX-License-Identifier: Apache-2.0
#pragma once
// One robot's analysis (robot_analysis.hpp) and records (robot_records.hpp), fed sample by sample:
// what hk-monitor does with every admitted sample of a robot, and what hk-experiment does with the
// samples of its in-process run. Both write the same records from the same samples.
//   sensors(seq, t, x)  a sensor frame: the sensor spectra, sensors.csv, the spectrogram files
//   motors(seq, y)      the motor frame answering `seq`: the motor spectra, motors.csv (with the
//                       simulated time of sensor frame `seq`)
//   state(s)            a ControllerState: det A and the singular values, state.csv
//   pose(...)           the plant's ground truth: pose.csv
// Repeated frames and frames of another size are ignored (and counted by the analysis); a state
// whose A is not finite is refused.

#include <cstdint>
#include <string>

#include "hk/monitor/figure_script.hpp"
#include "hk/monitor/robot_analysis.hpp"
#include "hk/monitor/robot_records.hpp"

namespace hk::monitor {

class RobotMonitor {
 public:
  // Throws what RobotRecords throws (a bad robot name, a folder that cannot be made).
  RobotMonitor(const std::string& root, const std::string& robot, int sensors, int motors,
               const AnalysisSettings& settings, double max_hz);

  void sensors(std::uint64_t seq, double sim_time_s, const double* x, int n);
  void motors(std::uint64_t seq, const double* y, int m);
  // s.t is set here, from the sensor frame s.seq. False when A is not n x m or not finite.
  bool state(StateRecord s, int n, int m);
  void pose(const PoseRecord& p);
  void health(const RobotRecords::HealthRecord& h) { records_.health(h); }
  void flush() { records_.flush(); }

  // What the figures can show so far (for FigureRenderer::render).
  FigureInputs figure_inputs(const std::string& title) const;

  const RobotAnalysis& analysis() const { return analysis_; }
  const std::string& dir() const { return records_.dir(); }
  std::uint64_t pose_samples() const { return pose_samples_; }

 private:
  RobotAnalysis analysis_;
  RobotRecords records_;
  std::uint64_t pose_samples_ = 0;
};

}  // namespace hk::monitor
