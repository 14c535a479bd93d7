// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/robot_monitor.hpp"

namespace hk::monitor {

RobotMonitor::RobotMonitor(const std::string& root, const std::string& robot, int sensors,
                           int motors, const AnalysisSettings& settings, double max_hz)
    : analysis_(sensors, motors, settings), records_(root, robot, sensors, motors, max_hz) {}

void RobotMonitor::sensors(std::uint64_t seq, double sim_time_s, const double* x, int n) {
  const std::uint64_t before = analysis_.counters().sensor_frames;
  const bool ready = analysis_.add_sensors(seq, sim_time_s, x, n);
  if (analysis_.counters().sensor_frames != before) records_.sensors(seq, sim_time_s, x);
  if (ready) records_.spectra(SpectrumKind::kSensors, analysis_);
}

void RobotMonitor::motors(std::uint64_t seq, const double* y, int m) {
  const std::uint64_t before = analysis_.counters().motor_frames;
  const bool ready = analysis_.add_motors(seq, y, m);
  if (analysis_.counters().motor_frames != before) {
    records_.motors(seq, analysis_.time_of_seq(seq), y);
  }
  if (ready) records_.spectra(SpectrumKind::kMotors, analysis_);
}

bool RobotMonitor::state(StateRecord s, int n, int m) {
  if (s.A == nullptr || !analysis_.add_model(s.A, n, m)) return false;
  s.t = analysis_.time_of_seq(s.seq);
  records_.state(s, analysis_.model());
  return true;
}

void RobotMonitor::pose(const PoseRecord& p) {
  records_.pose(p);
  ++pose_samples_;
}

FigureInputs RobotMonitor::figure_inputs(const std::string& title) const {
  const auto& c = analysis_.counters();
  const auto window = [](const auto& stft) { return stft.front()->window_samples(); };
  FigureInputs in;
  in.dir = records_.dir();
  in.robot = title;
  in.sensors = analysis_.sensors();
  in.motors = analysis_.motors();
  in.sensor_spectra = c.sensor_frames > window(analysis_.spectra(SpectrumKind::kSensors));
  in.motor_spectra = c.motor_frames > window(analysis_.spectra(SpectrumKind::kMotors));
  in.state = c.state_samples > 1;
  in.motor_values = c.motor_frames > 1;
  in.pose = pose_samples_ > 1;
  in.channel_names = analysis_.settings().channel_names;
  return in;
}

}  // namespace hk::monitor
