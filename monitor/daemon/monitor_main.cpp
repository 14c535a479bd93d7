// SPDX-License-Identifier: Apache-2.0
// hk-monitor: watches robots over DDS. Flags (or a --config file) -> MonitorNodeConfig ->
// participant -> MonitorNode::run (monitor/node). What the node does: monitor_node.hpp.

#include <sys/resource.h>

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/daemon_options.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/finite_validators.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/dashboard/listen_address.hpp"
#include "hk/node/monitor_flags.hpp"
#include "hk/node/monitor_node.hpp"

int main(int argc, char** argv) {
  hk::node::MonitorNodeConfig o;
  bool all = false;
  hk::common::DaemonCommandLine cli(
      "hk-monitor",
      "hk-monitor: watches robots over DDS: det A and the singular values of the model A, "
      "short-time Fourier spectra of every sensor and motor channel, loop health. Publishes them "
      "on hk/monitor_report, shows a live view, writes CSV logs and PNG figures into OUT/ROBOT/.",
      0, {"", "", "also write the run's summary (what OUT/monitor.json holds) to this file"});
  CLI::App& app = cli.app();
  auto* robot =
      app.add_option("--robot", o.robot, "monitor only this robot")
          ->check([](const std::string& name) { return hk::common::robot_name_problem(name); });
  app.add_flag("--all", all, "monitor every robot on the domain (the default)")->excludes(robot);
  app.add_option("--max-robots", o.max_robots,
                 "track at most this many robots; samples of further robots are refused and "
                 "counted")
      ->check(hk::common::FiniteRange(1, 1000))
      ->capture_default_str();
  app.add_option("--out", o.out, "directory of the records and figures (one folder per robot)")
      ->capture_default_str();
  hk::node::add_analysis_flags(app, o.analysis, o.max_hz);
  app.add_option("--figures-every", o.figures_every_s,
                 "render the figures every this many seconds while running (0: only at exit)")
      ->check(hk::common::FiniteRange(0.0, 1e7))
      ->capture_default_str();
  app.add_flag("--no-figures", o.no_figures, "write no PNG figures (CSV logs only)");
  hk::common::add_word_option(app, "--view", o.view, hk::node::view_mode_words(),
                              "live view: auto (refreshed in place on a terminal, plain lines "
                              "otherwise), live, lines, none");
  app.add_option("--view-every", o.view_every_s, "seconds between view updates and reports")
      ->check(hk::common::FiniteRange(0.05, 3600.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: run until a signal)")
      ->check(hk::common::FiniteRange(0.0, 1e7));
  app.add_option("--idle-exit", o.idle_exit_s,
                 "stop this many seconds after the last sample, once a robot was seen (0: never)")
      ->check(hk::common::FiniteRange(0.0, 1e7));
  o.http_root = HK_DASHBOARD_WEB_DIR;
  auto* http =
      app.add_option("--http", o.http,
                     "serve the live dashboard on HOST:PORT (e.g. 127.0.0.1:8080; port 0: any free "
                     "port, logged); another host than loopback only when given")
          ->check([](const std::string& text) {
            hk::dashboard::ListenAddress parsed;
            return hk::dashboard::parse_listen_address(text, &parsed);
          });
  app.add_flag("--http-control", o.http_control,
               "let the dashboard's page set parameters (through hk/params, as hk-param does); "
               "a write path, off by default")
      ->needs(http);
  app.add_option(
         "--http-origin", o.http_origins,
         "a web page's origin a Foxglove client may connect from (e.g. "
         "https://app.foxglove.dev, or file:// for the desktop apps); repeatable. Command-line "
         "clients send none")
      ->check([](const std::string& text) { return hk::dashboard::origin_problem(text); })
      ->needs(http);
  app.add_flag("--no-foxglove", o.no_foxglove,
               "do not speak the Foxglove WebSocket protocol on the dashboard's port")
      ->needs(http);
  app.add_option("--foxglove-max-hz", o.foxglove_max_hz,
                 "messages a second per Foxglove channel at most; a faster topic is thinned")
      ->check(hk::common::FiniteRange(1.0, 10000.0))
      ->capture_default_str()
      ->needs(http);
  app.add_option("--basin-curvature", o.basin_curvature,
                 "the robots run in hk-plant's basin of this curvature (its --basin-curvature, "
                 "1/m; rim at r = 5 m): the dashboard draws its contours on the path. 0: flat")
      ->check(hk::common::FiniteRange(0.0, 0.12))
      ->capture_default_str()
      ->needs(http);
  app.add_option("--http-token", o.http_token_file,
                 "the page's stream and Foxglove clients need a token (made at start-up, written "
                 "to this file with mode 0600): open http://HOST:PORT/?token=TOKEN, and "
                 "ws://HOST:PORT/?token=TOKEN in Foxglove")
      ->needs(http);
  app.add_option("--http-root", o.http_root, "the dashboard page's files")->capture_default_str();
  app.add_option("--http-every", o.http_every_s, "seconds between the dashboard's frames")
      ->check(hk::common::FiniteRange(0.02, 10.0))
      ->capture_default_str();
  app.add_option("--http-max-clients", o.http_max_clients,
                 "dashboard clients at once; further ones are refused (503) and counted")
      ->check(hk::common::FiniteRange(1, 64))
      ->capture_default_str();
  if (const int status = cli.parse(argc, argv); status >= 0) return status;
  const hk::common::DaemonOptions& daemon = cli.options();
  o.domain = daemon.domain;
  if (const std::string problem = hk::node::analysis_problem(o.analysis); !problem.empty()) {
    std::fprintf(stderr, "hk-monitor: %s\n", problem.c_str());
    return 2;
  }
  // The dashboard has no login: its write path stays on this machine, behind a token.
  if (o.http_control) {
    hk::dashboard::ListenAddress listen;
    hk::dashboard::parse_listen_address(o.http, &listen);
    if (listen.host.rfind("127.", 0) != 0) {
      std::fprintf(stderr,
                   "hk-monitor: --http-control needs a loopback --http address (127.x.x.x), not "
                   "%s: the dashboard has no login\n",
                   listen.host.c_str());
      return 2;
    }
    // Without a token every local process could set parameters through the page's stream.
    if (o.http_token_file.empty()) {
      std::fprintf(stderr,
                   "hk-monitor: --http-control needs --http-token FILE: the stream that sets "
                   "parameters opens only with the token written there (mode 0600)\n");
      return 2;
    }
  }
  // Records need seven descriptors per robot and gnuplot a few: take what the hard limit allows.
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &files);
  }
  hk::common::install_shutdown_handlers();
  try {
    // With --robot R only R's writers take room in the table of writers by partition.
    hk::common::DdsParticipant participant(
        daemon.domain, daemon.profile, "hk-monitor", "monitor", "",
        {o.robot.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.robot}, {}});
    hk::node::MonitorNode node(o, participant);
    hk::common::log_printf(hk::common::LogLevel::kInfo,
                           "hk-monitor: %s, domain %d, profile %s, records in %s",
                           o.robot.empty() ? "all robots" : ("robot " + o.robot).c_str(),
                           daemon.domain, participant.profile_path().c_str(), o.out.c_str());
    node.run();
    cli.write_stats(node.summary());
  } catch (const std::exception& e) {
    hk::common::log_printf(hk::common::LogLevel::kError, "hk-monitor: %s", e.what());
    return 1;
  }
  return 0;
}
