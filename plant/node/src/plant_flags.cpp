// SPDX-License-Identifier: Apache-2.0
#include "hk/node/plant_flags.hpp"

#include <string>

#include "hk/common/command_line.hpp"
#include "hk/common/finite_validators.hpp"

namespace hk::node {

void add_plant_flags(CLI::App& app, PlantFlags& w, PlantNodeConfig& c) {
  hk::common::add_word_option(app, "--robot", w.plant.robot, hk::plant::robot_words(),
                              "wheeled (two-wheeled robot), sphere (spherical robot) or snake (a "
                              "chain of segments with angle servos)");
  hk::common::add_word_option(
      app, "--sensors", w.plant.sensors, hk::plant::sensor_set_words(),
      "sensor set: wheel (wheeled robot; the default there), axis (sphere, the body "
      "z axis in world coordinates; the default there), vertical (sphere, the body "
      "axes projected on the world z axis: Exp. IV) or ir (sphere, six infra-red "
      "sensors), joint (snake, its joint angles; the default there)")
      ->each([&w](const std::string&) { w.sensors_given = true; })
      ->default_str("");
  hk::common::add_word_option(app, "--env", w.plant.environment, hk::plant::environment_words(),
                              "flat ground or the paraboloid basin");
  app.add_option("--step", w.plant.step_s, "physics step in seconds")
      ->check(hk::common::FiniteRange(1e-4, 0.05))
      ->capture_default_str();
  app.add_option("--control-interval", c.control_interval,
                 "physics steps per sensor frame (2 with a 0.01 s step: 50 Hz, the paper's rate)")
      ->check(hk::common::FiniteRange(1, 1000))
      ->capture_default_str();
  app.add_option("--noise", w.plant.sensor_noise, "amplitude of uniform sensor noise U(-a, a)")
      ->check(hk::common::FiniteRange(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--seed", w.plant.seed, "seed of the sensor noise")->capture_default_str();
  app.add_option("--shell-damping", w.plant.shell_damping_Nms,
                 "sphere: the shell's rolling damping torque -c omega, c in N m s (ours: the "
                 "paper gives none)")
      ->check(hk::common::FiniteRange(0.0, 10.0))
      ->capture_default_str();
  app.add_option("--basin-curvature", w.plant.basin_curvature,
                 "basin: k of the bowl z = k r^2 (1/m; rim at r = 5 m; ours: the paper gives none)")
      ->check(hk::common::FiniteRange(0.01, 0.12))
      ->capture_default_str();
  app.add_option("--segments", w.plant.snake_segments, "snake: segments (joints: one fewer)")
      ->check(hk::common::FiniteRange(3, 21))
      ->capture_default_str();
  app.add_option("--snake-axes", w.plant.snake_axes,
                 "snake: axes per joint: 1 (bends in the ground's plane) or 2 (also lifts)")
      ->check(hk::common::FiniteRange(1, 2))
      ->capture_default_str();
  app.add_option("--snake-torque", w.plant.snake_torque_Nm,
                 "snake: a servo's largest torque in N m (ours: the paper gives none)")
      ->check(hk::common::FiniteRange(0.1, 10.0))
      ->capture_default_str();
  app.add_option("--motor-deadline", c.motor_deadline_s,
                 "realtime: seconds without a motor frame before the safe state (0: five "
                 "control periods)")
      ->check(hk::common::FiniteRange(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--resend", c.resend_s,
                 "lockstep: seconds before an unanswered sensor frame is sent again")
      ->check(hk::common::FiniteRange(0.001, 10.0))
      ->capture_default_str();
  app.add_option(
         "--answer-timeout", c.answer_timeout_s,
         "lockstep: give up (exit 1, naming the robot's missing controller) after this many "
         "seconds without the answer to a frame (0: wait for ever)")
      ->check(hk::common::FiniteRange(0.0, 86400.0))
      ->capture_default_str();
  app.add_option("--frames", c.frames, "stop after this many sensor frames (0: run until a signal)")
      ->capture_default_str();
  app.add_option("--wait-readers-timeout", c.wait_readers_timeout_s,
                 "give up waiting for --wait-readers after this many seconds (exit 1)")
      ->check(hk::common::FiniteRange(0.001, 1e7))
      ->capture_default_str();
}

hk::plant::PlantConfig plant_config(const PlantFlags& flags) {
  hk::plant::PlantConfig config = flags.plant;
  if (!flags.sensors_given) {
    config.sensors = config.robot == hk::plant::Robot::kWheeled
                         ? hk::plant::SensorSet::kWheelVelocity
                     : config.robot == hk::plant::Robot::kSnake ? hk::plant::SensorSet::kJointAngles
                                                                : hk::plant::SensorSet::kAxis;
  }
  return config;
}

}  // namespace hk::node
