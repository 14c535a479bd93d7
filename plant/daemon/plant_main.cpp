// SPDX-License-Identifier: Apache-2.0
// hk-plant: a simulated robot (ODE) as a DDS daemon. Flags (or a --config file) -> PlantConfig and
// PlantNodeConfig -> plant, participant -> PlantNode::run (plant/node). What the node does:
// plant_node.hpp.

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
#include "hk/node/plant_node.hpp"
#include "hk/plant/plant.hpp"

namespace {

using hk::common::LogLevel;

struct PlantFlags {
  hk::plant::PlantConfig plant;
  bool sensors_given = false;
};

void add_plant_flags(CLI::App& app, PlantFlags& w, hk::node::PlantNodeConfig& c) {
  hk::common::add_word_option(app, "--robot", w.plant.robot, hk::plant::robot_words(),
                              "wheeled (two-wheeled robot) or sphere (spherical robot)");
  hk::common::add_word_option(
      app, "--sensors", w.plant.sensors, hk::plant::sensor_set_words(),
      "sensor set: wheel (wheeled robot; the default there), axis (sphere, the body "
      "z axis in world coordinates; the default there), vertical (sphere, the body "
      "axes projected on the world z axis: Exp. IV) or ir (sphere, six infra-red "
      "sensors)")
      ->each([&w](const std::string&) { w.sensors_given = true; })
      ->default_str("");
  hk::common::add_word_option(app, "--env", w.plant.environment, hk::plant::environment_words(),
                              "flat ground or the paraboloid basin");
  app.add_option("--step", w.plant.step_s, "physics step in seconds")
      ->check(CLI::Range(1e-4, 0.05))
      ->capture_default_str();
  app.add_option("--control-interval", c.control_interval,
                 "physics steps per sensor frame (2 with a 0.01 s step: 50 Hz, the paper's rate)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--noise", w.plant.sensor_noise, "amplitude of uniform sensor noise U(-a, a)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--seed", w.plant.seed, "seed of the sensor noise")->capture_default_str();
  app.add_option("--motor-deadline", c.motor_deadline_s,
                 "realtime: seconds without a motor frame before the safe state (0: five "
                 "control periods)")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--resend", c.resend_s,
                 "lockstep: seconds before an unanswered sensor frame is sent again")
      ->check(CLI::Range(0.001, 10.0))
      ->capture_default_str();
  app.add_option("--frames", c.frames, "stop after this many sensor frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--wait-readers-timeout", c.wait_readers_timeout_s,
                 "give up waiting for --wait-readers after this many seconds (exit 1)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  hk::common::DaemonCommandLine cli(
      "hk-plant",
      "hk-plant: a simulated robot (ODE) as a DDS daemon. Publishes hk/sensors and hk/pose for "
      "robot NAME and applies the hk/motors frames addressed to it.",
      hk::common::kRobotName | hk::common::kMode | hk::common::kWaitReaders,
      {"realtime (fixed-rate loop) or lockstep (wait for each answer; as fast as possible, "
       "deterministic)",
       "before the first frame, wait until this many hk/sensors readers are matched (e.g. 2: the "
       "controller and a monitor that must see every frame)",
       "write the run's figures (frames, rates, round trips, CPU time) as JSON at exit"});
  PlantFlags words;
  hk::node::PlantNodeConfig config;
  add_plant_flags(cli.app(), words, config);
  if (const int status = cli.parse(argc, argv); status >= 0) return status;
  hk::plant::PlantConfig& plant_config = words.plant;
  if (!words.sensors_given) {
    plant_config.sensors = plant_config.robot == hk::plant::Robot::kWheeled
                               ? hk::plant::SensorSet::kWheelVelocity
                               : hk::plant::SensorSet::kAxis;
  }
  const hk::common::DaemonOptions& o = cli.options();
  static_cast<hk::common::NodeBasics&>(config) = o.basics();

  hk::common::install_shutdown_handlers();
  try {
    hk::plant::Plant plant(plant_config);
    hk::common::DdsParticipant participant(o.domain, o.profile, "hk-plant/" + o.name, "plant",
                                           o.name);
    hk::node::PlantNode node(config, plant, participant);
    hk::common::log_printf(
        LogLevel::kInfo,
        "hk-plant: %s: %s robot, %s sensors (%d), %s, %s mode, %.0f Hz control, domain %d, "
        "profile %s",
        o.name.c_str(), to_string(plant_config.robot).c_str(),
        to_string(plant_config.sensors).c_str(), plant.sensors(),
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
  } catch (const std::exception& e) {
    hk::common::log_printf(LogLevel::kError, "hk-plant: %s", e.what());
    return 1;
  }
  return 0;
}
