// SPDX-License-Identifier: Apache-2.0
#pragma once
// What hk-monitor keeps of one robot: its analysis, records and figures, the newest state and
// health, and the writers it follows; and the text view of the robots (monitor_view.cpp).

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hk/common/writer_pin.hpp"
#include "hk/dashboard/live_robot.hpp"
#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/robot_monitor.hpp"
#include "observation.h"

namespace hk::node {

// A pinned plant or controller silent this long is no longer followed (a restart is).
constexpr std::int64_t kPinRelease_ns = 1'000'000'000;

struct MonitoredRobot {
  std::string name;
  std::unique_ptr<hk::monitor::RobotMonitor> monitor;  // analysis and records
  std::unique_ptr<hk::monitor::FigureRenderer> figures;
  std::unique_ptr<hk::dashboard::LiveRobot> live;  // with the dashboard only
  double live_spectrum_t[2] = {0, 0};              // sensors, motors: the newest column sent
  std::vector<double> live_columns;                // a column of every channel, reused
  bool parameters_asked = false;                   // --http-control: listed once it runs
  std::vector<double> motors_now;                  // the newest motor values (for the scene)
  std::uint64_t state_step = 0;
  double E = 0;
  bool learning_frozen = false, learn_controller = false;
  std::map<std::string, hk::DaemonHealth> health;  // by daemon
  std::uint64_t frames_at_last_view = 0;
  double rate_hz = 0;
  // One plant and one controller per robot: frames from other writers are dropped before the
  // analysis (a spoofer's seq jumps would otherwise restart the spectra on every frame).
  hk::common::WriterPin sensor_writer{kPinRelease_ns}, motor_writer{kPinRelease_ns};
  std::uint64_t foreign_frames = 0, invalid_frames = 0;
  std::uint64_t invalid_health = 0, foreign_answers = 0;  // refused: NaN, not its controller's
};

// Prints the view of every robot to stdout: live (redrawn in place) or one line per robot.
void show_robots(const std::map<std::string, MonitoredRobot>& robots, bool live, int domain);

}  // namespace hk::node
