// SPDX-License-Identifier: Apache-2.0
// hk-plant: a simulated robot (ODE) as a DDS daemon. Flags (or a --config file) -> PlantConfig and
// PlantNodeConfig -> plant, participant -> PlantNode::run (plant/node). What the node does:
// plant_node.hpp.

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/daemon_options.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/shutdown_signal.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/node/plant_flags.hpp"
#include "hk/node/plant_node.hpp"
#include "hk/plant/plant.hpp"

namespace {
using hk::common::LogLevel;
}  // namespace

int main(int argc, char** argv) {
  hk::common::DaemonCommandLine cli(
      "hk-plant",
      "hk-plant: a simulated robot (ODE) as a DDS daemon. Publishes hk/sensors and hk/pose for "
      "robot NAME and applies the hk/motors frames addressed to it. With --robots, a fleet: each "
      "robot in its own world, all stepped by one loop (realtime mode), with one DDS "
      "participant.",
      hk::common::kRobotName | hk::common::kMode | hk::common::kWaitReaders | hk::common::kFleet,
      {"realtime (fixed-rate loop) or lockstep (wait for each answer; as fast as possible, "
       "deterministic)",
       "before the first frame, wait until this many hk/sensors readers are matched (e.g. 2: the "
       "controller and a monitor that must see every frame)",
       "write the run's figures (frames, rates, round trips, CPU time) as JSON at exit"});
  hk::node::PlantFlags words;
  hk::node::PlantNodeConfig config;
  hk::node::add_plant_flags(cli.app(), words, config);
  if (const int status = cli.parse(argc, argv); status >= 0) return status;
  const hk::plant::PlantConfig plant_config = hk::node::plant_config(words);
  const hk::common::DaemonOptions& o = cli.options();
  static_cast<hk::common::NodeBasics&>(config) = o.basics();

  hk::common::install_shutdown_handlers();
  try {
    const hk::common::RobotRoster roster = o.roster();
    // Robot i of a fleet draws its sensor noise from seed + i: independent worlds.
    std::vector<std::unique_ptr<hk::plant::Plant>> plants;
    for (int i = 0; i < roster.size(); ++i) {
      hk::plant::PlantConfig c = plant_config;
      c.seed = plant_config.seed + static_cast<std::uint64_t>(i);
      plants.push_back(std::make_unique<hk::plant::Plant>(c));
    }
    const bool fleet = !o.robots.empty();
    // A fleet's participant has the plant identity (DDS Security), or $HK_IDENTITY's: its
    // permissions must grant every robot's partition (make-security.sh --fleet).
    hk::common::DdsParticipant participant(o.domain, o.profile, "hk-plant/" + roster.name(0),
                                           "plant", fleet ? "" : o.name,
                                           {roster.names(), {hk::topics::kMotors}});
    hk::node::PlantNode node(config, roster, plants, participant);
    hk::common::log_printf(
        LogLevel::kInfo,
        "hk-plant: %s: %s robot, %s sensors (%d), %s, %s mode, %.0f Hz control, domain %d, "
        "profile %s",
        roster.label().c_str(), to_string(plant_config.robot).c_str(),
        to_string(plant_config.sensors).c_str(), plants[0]->sensors(),
        to_string(plant_config.environment).c_str(), hk::common::mode_name(o.mode),
        1.0 / node.control_period_s(), o.domain, participant.profile_path().c_str());
    if (!node.wait_for_readers()) return 1;
    cli.request_realtime_if_asked();
    node.run();
    node.log_summary();
    nlohmann::json stats = node.stats();
    stats["robot"] = to_string(plant_config.robot);
    stats["sensors"] = to_string(plant_config.sensors);
    stats["env"] = to_string(plant_config.environment);
    cli.write_stats(stats);
    if (node.gave_up()) return 1;
  } catch (const std::exception& e) {
    hk::common::log_printf(LogLevel::kError, "hk-plant: %s", e.what());
    return 1;
  }
  return 0;
}
