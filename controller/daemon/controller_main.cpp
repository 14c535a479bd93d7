// SPDX-License-Identifier: Apache-2.0
// hk-controller: the homeokinetic controller (Der, Hesse, Martius 2006) as a DDS daemon for one
// robot. Flags (or a --config file) -> ControllerNodeConfig -> participant -> ControllerNode::run
// (controller/node). What the node does, and in which thread: controller_node.hpp.

#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/daemon_options.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/node/controller_node.hpp"
#include "parameter_flags.hpp"

namespace {

using hk::common::LogLevel;

void add_controller_flags(CLI::App& app, hk::node::ControllerNodeConfig& c) {
  app.add_option("--rate", c.rate_hz, "realtime: control rate in Hz")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--sensors", c.sensors, "n (0: from the first sensor frame)")
      ->check(CLI::Range(0, static_cast<int>(hk::SENSORS_MAX)));
  app.add_option("--motors", c.motors, "m (0: the plant's motor count in the first frame)")
      ->check(CLI::Range(0, static_cast<int>(hk::MOTORS_MAX)));
  app.add_option("--checkpoint", c.checkpoint,
                 "checkpoint file (JSON): resumed from at start unless --fresh, written every "
                 "--checkpoint-every steps and at exit");
  app.add_option("--checkpoint-every", c.checkpoint_every,
                 "steps between checkpoints (0: only at exit)")
      ->capture_default_str();
  app.add_flag("--fresh", c.fresh, "ignore an existing checkpoint and start from the parameters");
  app.add_option("--state-every", c.state_every,
                 "publish hk/state every this many steps (0: never)")
      ->capture_default_str();
  app.add_option("--sensor-deadline", c.sensor_deadline_s,
                 "seconds without a sensor frame before learning freezes (0: five periods in "
                 "realtime, 1 s in lockstep)")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--max-abs-sensor", c.max_abs_sensor, "frames with a larger |x| are rejected")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--steps", c.steps,
                 "stop after answering this many new frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--idle-exit", c.idle_exit_s,
                 "exit after this many seconds without a sensor frame (0: never)")
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--record-sensors", c.record_sensors,
                 "write every learnt-from sensor vector as CSV (hk-replay's input format)");
  app.add_option("--record-motors", c.record_motors,
                 "write step,y0..,E per step as CSV (hk-replay's output format)");
}

}  // namespace

int main(int argc, char** argv) {
  hk::common::DaemonCommandLine cli(
      "hk-controller",
      "hk-controller: the homeokinetic controller (Der, Hesse, Martius 2006) as a DDS daemon for "
      "robot NAME: answers its hk/sensors frames on hk/motors, learning C, h (Eq. 11) and A, b "
      "(Eq. 12) from \"do nothing / know nothing\".",
      hk::common::kRobotName | hk::common::kMode | hk::common::kWaitReaders,
      {"realtime (fixed-rate loop) or lockstep (answer every frame)",
       "answer no frame until this many hk/motors readers are matched (e.g. 2: the plant and a "
       "monitor that must see every answer; a lockstep plant re-sends meanwhile)",
       "write the run's figures (steps, loop wake-up latency, CPU time) as JSON at exit"});
  hk::node::ControllerNodeConfig config;
  add_controller_flags(cli.app(), config);
  const hk::controller::ParameterFlags parameter_flags(cli.app());
  if (const int status = cli.parse(argc, argv); status >= 0) return status;
  if (const std::string error = parameter_flags.apply(config.params); !error.empty()) {
    std::fprintf(stderr, "hk-controller: %s\n", error.c_str());
    return 2;
  }
  const hk::common::DaemonOptions& o = cli.options();
  static_cast<hk::common::NodeBasics&>(config) = o.basics();

  hk::common::install_shutdown_handlers();
  try {
    hk::common::DdsParticipant participant(o.domain, o.profile, "hk-controller/" + o.name,
                                           "controller", o.name);
    hk::node::ControllerNode node(config, participant);
    hk::common::log_printf(LogLevel::kInfo, "hk-controller: %s: %s mode%s, domain %d, profile %s",
                           o.name.c_str(), hk::common::mode_name(o.mode),
                           o.mode == hk::common::LoopMode::kRealtime
                               ? (" at " + std::to_string(config.rate_hz) + " Hz").c_str()
                               : "",
                           o.domain, participant.profile_path().c_str());
    cli.request_realtime_if_asked();
    node.run();
    node.log_summary();
    cli.write_stats(node.stats());
    if (node.final_checkpoint_failed()) return 1;  // the learnt state of this run is not saved
  } catch (const std::exception& e) {
    hk::common::log_printf(LogLevel::kError, "hk-controller: %s", e.what());
    return 1;
  }
  return 0;
}
