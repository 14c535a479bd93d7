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

// A CLI11 check from one of plant_config.hpp's parsers: the words are listed there only.
template <typename Parse>
std::function<std::string(const std::string&)> word_of(Parse parse) {
  return [parse](const std::string& word) {
    try {
      parse(word);
      return std::string();
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
  };
}

struct PlantWords {
  std::string robot = "sphere", sensors, env = "flat";
  double step_s = 0.01, noise = 0.0;
  std::uint64_t seed = 1;
};

void add_plant_flags(CLI::App& app, PlantWords& w, hk::node::PlantNodeConfig& c) {
  app.add_option("--robot", w.robot, "wheeled (two-wheeled robot) or sphere (spherical robot)")
      ->check(word_of(hk::plant::parse_robot))
      ->capture_default_str();
  app.add_option("--sensors", w.sensors,
                 "sensor set: wheel (wheeled robot; the default there), axis (sphere, the body "
                 "z axis in world coordinates; the default there), vertical (sphere, the body "
                 "axes projected on the world z axis: Exp. IV) or ir (sphere, six infra-red "
                 "sensors)")
      ->check(word_of(hk::plant::parse_sensor_set));
  app.add_option("--env", w.env, "flat ground or the paraboloid basin")
      ->check(word_of(hk::plant::parse_environment))
      ->capture_default_str();
  app.add_option("--step", w.step_s, "physics step in seconds")
      ->check(CLI::Range(1e-4, 0.05))
      ->capture_default_str();
  app.add_option("--control-interval", c.control_interval,
                 "physics steps per sensor frame (2 with a 0.01 s step: 50 Hz, the paper's rate)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--noise", w.noise, "amplitude of uniform sensor noise U(-a, a)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--seed", w.seed, "seed of the sensor noise")->capture_default_str();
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
  PlantWords words;
  hk::node::PlantNodeConfig config;
  add_plant_flags(cli.app(), words, config);
  if (const int status = cli.parse(argc, argv); status >= 0) return status;
  if (words.sensors.empty()) words.sensors = words.robot == "wheeled" ? "wheel" : "axis";
  const hk::common::DaemonOptions& o = cli.options();
  config.name = o.name;
  config.mode = o.mode;
  config.wait_readers = o.wait_readers;

  hk::common::install_shutdown_handlers();
  try {
    hk::plant::PlantConfig plant_config;
    plant_config.robot = hk::plant::parse_robot(words.robot);
    plant_config.sensors = hk::plant::parse_sensor_set(words.sensors);
    plant_config.environment = hk::plant::parse_environment(words.env);
    plant_config.step_s = words.step_s;
    plant_config.sensor_noise = words.noise;
    plant_config.seed = words.seed;
    hk::plant::Plant plant(plant_config);
    hk::common::DdsParticipant participant(o.domain, o.profile, "hk-plant/" + o.name, "plant",
                                           o.name);
    hk::node::PlantNode node(config, plant, participant);
    hk::common::log_printf(
        LogLevel::kInfo,
        "hk-plant: %s: %s robot, %s sensors (%d), %s, %s mode, %.0f Hz control, domain %d, "
        "profile %s",
        o.name.c_str(), words.robot.c_str(), words.sensors.c_str(), plant.sensors(),
        words.env.c_str(), hk::common::mode_name(o.mode), 1.0 / node.control_period_s(), o.domain,
        participant.profile_path().c_str());
    if (!node.wait_for_readers()) return 1;
    cli.request_realtime_if_asked();
    node.run();
    node.log_summary();
    nlohmann::json stats = node.stats();
    stats["robot"] = words.robot;
    stats["sensors"] = words.sensors;
    stats["env"] = words.env;
    cli.write_stats(stats);
  } catch (const std::exception& e) {
    hk::common::log_printf(LogLevel::kError, "hk-plant: %s", e.what());
    return 1;
  }
  return 0;
}
