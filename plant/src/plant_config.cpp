// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/plant_config.hpp"

#include <cmath>
#include <stdexcept>

namespace hk::plant {
namespace {

template <typename Choice>
Choice parse(const std::map<std::string, Choice>& words, const char* what,
             const std::string& word) {
  if (const auto it = words.find(word); it != words.end()) return it->second;
  std::string choices;
  for (const auto& [w, choice] : words) choices += (choices.empty() ? "" : ", ") + w;
  throw std::invalid_argument(std::string("unknown ") + what + " '" + word + "' (choose " +
                              choices + ")");
}

template <typename Choice>
std::string word_of(const std::map<std::string, Choice>& words, Choice choice) {
  for (const auto& [w, c] : words) {
    if (c == choice) return w;
  }
  return "?";
}

}  // namespace

const std::map<std::string, Robot>& robot_words() {
  static const std::map<std::string, Robot> words{
      {"wheeled", Robot::kWheeled}, {"sphere", Robot::kSphere}, {"snake", Robot::kSnake}};
  return words;
}

const std::map<std::string, SensorSet>& sensor_set_words() {
  static const std::map<std::string, SensorSet> words{{"wheel", SensorSet::kWheelVelocity},
                                                      {"axis", SensorSet::kAxis},
                                                      {"vertical", SensorSet::kVertical},
                                                      {"ir", SensorSet::kInfrared},
                                                      {"joint", SensorSet::kJointAngles}};
  return words;
}

const std::map<std::string, Environment>& environment_words() {
  static const std::map<std::string, Environment> words{{"flat", Environment::kFlat},
                                                        {"basin", Environment::kBasin}};
  return words;
}

Robot parse_robot(const std::string& word) { return parse(robot_words(), "robot", word); }

SensorSet parse_sensor_set(const std::string& word) {
  return parse(sensor_set_words(), "sensor set", word);
}

Environment parse_environment(const std::string& word) {
  return parse(environment_words(), "environment", word);
}

std::string to_string(Robot robot) { return word_of(robot_words(), robot); }
std::string to_string(SensorSet sensors) { return word_of(sensor_set_words(), sensors); }
std::string to_string(Environment environment) { return word_of(environment_words(), environment); }

void validate(const PlantConfig& config) {
  if (config.robot == Robot::kWheeled && config.sensors != SensorSet::kWheelVelocity) {
    throw std::invalid_argument(
        "the wheeled robot senses its wheel velocities only (sensors 'wheel')");
  }
  if (config.robot == Robot::kSphere &&
      (config.sensors == SensorSet::kWheelVelocity || config.sensors == SensorSet::kJointAngles)) {
    throw std::invalid_argument("the sphere has sensors 'axis', 'vertical' or 'ir'");
  }
  if ((config.robot == Robot::kSnake) != (config.sensors == SensorSet::kJointAngles)) {
    throw std::invalid_argument("the snake senses its joint angles only (sensors 'joint')");
  }
  if (config.robot == Robot::kSnake &&
      !(config.snake_segments >= 3 && config.snake_segments <= 21 &&
        (config.snake_axes == 1 || config.snake_axes == 2))) {
    throw std::invalid_argument("the snake has 3 to 21 segments and 1 or 2 axes per joint, got " +
                                std::to_string(config.snake_segments) + " and " +
                                std::to_string(config.snake_axes));
  }
  if (!(config.step_s >= 1e-4 && config.step_s <= 0.05)) {
    throw std::invalid_argument("physics step must be in [0.0001, 0.05] s, got " +
                                std::to_string(config.step_s));
  }
  if (!(config.sensor_noise >= 0.0 && config.sensor_noise <= 1.0)) {
    throw std::invalid_argument("sensor noise must be in [0, 1], got " +
                                std::to_string(config.sensor_noise));
  }
  if (!(config.snake_torque_Nm >= 0.1 && config.snake_torque_Nm <= 10.0)) {
    throw std::invalid_argument("snake servo torque must be in [0.1, 10] N m, got " +
                                std::to_string(config.snake_torque_Nm));
  }
  if (!(config.shell_damping_Nms >= 0.0 && config.shell_damping_Nms <= 10.0)) {
    throw std::invalid_argument("shell damping must be in [0, 10] N m s, got " +
                                std::to_string(config.shell_damping_Nms));
  }
  if (!(config.basin_curvature >= 0.01 && config.basin_curvature <= 0.12)) {
    throw std::invalid_argument("basin curvature must be in [0.01, 0.12] 1/m, got " +
                                std::to_string(config.basin_curvature));
  }
}

}  // namespace hk::plant
