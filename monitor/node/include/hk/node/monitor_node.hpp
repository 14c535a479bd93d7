// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-monitor's node: watches robots over DDS. It reads hk/sensors, hk/motors, hk/state, hk/pose
// and hk/health (of one robot's partition, or of every robot's); admits per robot only samples
// with a valid name, from a writer of that robot's partition, of the robot's size and wire
// version, from the robot's pinned plant and controller; computes det A and the singular values
// of A per ControllerState and a short-time Fourier transform of every sensor and motor channel
// (robot_analysis.hpp); publishes the results on hk/monitor_report and its own health on
// hk/health; shows a text view; writes CSV records (robot_records.hpp) and PNG figures
// (figure_renderer.hpp) into OUT/ROBOT/ while running and at the end, and OUT/monitor.json.
// With `http` set it also serves the live dashboard (dashboard_server.hpp): every robot's frame
// (live_robot.hpp) every http_every_s, with the controller's answers on hk/param_status; with
// http_control, the page's parameter requests go to hk/params (dashboard_command.hpp).

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/monitor/robot_analysis.hpp"

namespace hk::node {

// The live view: kAuto refreshes in place on a terminal and prints plain lines otherwise.
enum class ViewMode { kAuto, kLive, kLines, kNone };

// "auto", "live", "lines", "none": the words of --view, listed once.
inline std::map<std::string, ViewMode> view_mode_words() {
  return {{"auto", ViewMode::kAuto},
          {"live", ViewMode::kLive},
          {"lines", ViewMode::kLines},
          {"none", ViewMode::kNone}};
}

struct MonitorNodeConfig {
  std::string robot;  // empty: all
  int domain = 0;     // for the view
  std::string out = "out/monitor";
  hk::monitor::AnalysisSettings analysis;
  double max_hz = 10.0;
  double figures_every_s = 30.0;
  double view_every_s = 1.0;
  ViewMode view = ViewMode::kAuto;
  double duration_s = 0.0;
  double idle_exit_s = 0.0;
  bool no_figures = false;
  int max_robots = 32;
  // The live dashboard (dashboard/): off while `http` is empty, else HOST:PORT to listen on.
  std::string http;
  std::string http_root;      // the page's files (index.html, dashboard.js, ..., node_modules)
  double http_every_s = 0.1;  // one frame per robot this often
  int http_max_clients = 8;
  double basin_curvature = 0;  // > 0: the page draws that basin's contours on the path
  // Not empty: the streams need a token, made at start-up and written to this file (mode 0600).
  std::string http_token_file;
  // The page may set parameters (through hk/params, as hk-param does): a write path, off unless
  // asked for. Then the monitor also asks each new robot's controller for its parameters.
  bool http_control = false;
  // Foxglove clients (ws://HOST:PORT, subprotocol foxglove.websocket.v1) on the same port: every
  // robot's hk/* samples as CDR with their IDL schemas, and its body in 3D (foxglove_scene.hpp).
  bool no_foxglove = false;
  double foxglove_max_hz = 100;           // per channel; a faster topic is thinned to it
  std::vector<std::string> http_origins;  // web origins Foxglove clients may come from
};

class MonitorLoop;

class MonitorNode {
 public:
  MonitorNode(const MonitorNodeConfig& config, hk::common::DdsParticipant& participant);
  ~MonitorNode();
  // Until a signal, the duration or the idle exit; then the records, figures and monitor.json.
  void run();
  // After run(): what OUT/monitor.json holds.
  const nlohmann::json& summary() const;

 private:
  std::unique_ptr<MonitorLoop> loop_;
};

}  // namespace hk::node
