// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/plant_config.hpp"

#include <cmath>
#include <stdexcept>

namespace hk::plant {
namespace {

[[noreturn]] void unknown(const std::string& what, const std::string& word,
                          const std::string& choices) {
  throw std::invalid_argument("unknown " + what + " '" + word + "' (choose " + choices + ")");
}

}  // namespace

Robot parse_robot(const std::string& word) {
  if (word == "wheeled") return Robot::kWheeled;
  if (word == "sphere") return Robot::kSphere;
  unknown("robot", word, "wheeled or sphere");
}

SensorSet parse_sensor_set(const std::string& word) {
  if (word == "wheel") return SensorSet::kWheelVelocity;
  if (word == "axis") return SensorSet::kAxis;
  if (word == "vertical") return SensorSet::kVertical;
  if (word == "ir") return SensorSet::kInfrared;
  unknown("sensor set", word, "wheel, axis, vertical or ir");
}

Environment parse_environment(const std::string& word) {
  if (word == "flat") return Environment::kFlat;
  if (word == "basin") return Environment::kBasin;
  unknown("environment", word, "flat or basin");
}

std::string to_string(Robot robot) { return robot == Robot::kWheeled ? "wheeled" : "sphere"; }

std::string to_string(SensorSet sensors) {
  switch (sensors) {
    case SensorSet::kWheelVelocity:
      return "wheel";
    case SensorSet::kAxis:
      return "axis";
    case SensorSet::kVertical:
      return "vertical";
    case SensorSet::kInfrared:
      break;
  }
  return "ir";
}

std::string to_string(Environment environment) {
  return environment == Environment::kFlat ? "flat" : "basin";
}

void validate(const PlantConfig& config) {
  if (config.robot == Robot::kWheeled && config.sensors != SensorSet::kWheelVelocity) {
    throw std::invalid_argument(
        "the wheeled robot senses its wheel velocities only (sensors 'wheel')");
  }
  if (config.robot == Robot::kSphere && config.sensors == SensorSet::kWheelVelocity) {
    throw std::invalid_argument("the sphere has sensors 'axis', 'vertical' or 'ir', not 'wheel'");
  }
  if (!(config.step_s >= 1e-4 && config.step_s <= 0.05)) {
    throw std::invalid_argument("physics step must be in [0.0001, 0.05] s, got " +
                                std::to_string(config.step_s));
  }
  if (!(config.sensor_noise >= 0.0 && config.sensor_noise <= 1.0)) {
    throw std::invalid_argument("sensor noise must be in [0, 1], got " +
                                std::to_string(config.sensor_noise));
  }
}

}  // namespace hk::plant
