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
#include "hk/common/topic_names.hpp"
#include "hk/node/controller_flags.hpp"
#include "hk/node/controller_node.hpp"
#include "parameter_flags.hpp"

namespace {

using hk::common::LogLevel;

}  // namespace

int main(int argc, char** argv) {
  hk::common::DaemonCommandLine cli(
      "hk-controller",
      "hk-controller: the homeokinetic controller (Der, Hesse, Martius 2006) as a DDS daemon for "
      "robot NAME: answers its hk/sensors frames on hk/motors, learning C, h (Eq. 11) and A, b "
      "(Eq. 12) from \"do nothing / know nothing\". With --robots, a fleet: one learning state, "
      "parameters and checkpoint per robot, one loop and one DDS participant.",
      hk::common::kRobotName | hk::common::kMode | hk::common::kWaitReaders | hk::common::kFleet,
      {"realtime (fixed-rate loop) or lockstep (answer every frame)",
       "answer no frame until this many hk/motors readers are matched (e.g. 2: the plant and a "
       "monitor that must see every answer; a lockstep plant re-sends meanwhile)",
       "write the run's figures (steps, loop wake-up latency, CPU time) as JSON at exit"});
  hk::node::ControllerNodeConfig config;
  hk::node::add_controller_flags(cli.app(), config);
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
    const hk::common::RobotRoster roster = o.roster();
    const bool fleet = !o.robots.empty();
    // A fleet's participant has the controller identity (DDS Security), or $HK_IDENTITY's: its
    // permissions must grant every robot's partition (make-security.sh --fleet).
    hk::common::DdsParticipant participant(o.domain, o.profile, "hk-controller/" + roster.name(0),
                                           "controller", fleet ? "" : o.name,
                                           {roster.names(), {hk::topics::kSensors}});
    hk::node::ControllerNode node(config, roster, participant);
    char rate[48] = "";
    if (o.mode == hk::common::LoopMode::kRealtime) {
      std::snprintf(rate, sizeof rate, " at %g Hz", config.rate_hz);
    }
    hk::common::log_printf(LogLevel::kInfo, "hk-controller: %s: %s mode%s, domain %d, profile %s",
                           roster.label().c_str(), hk::common::mode_name(o.mode), rate, o.domain,
                           participant.profile_path().c_str());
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
