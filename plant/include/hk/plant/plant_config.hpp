// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a plant is: which robot, which sensors, which environment, and the simulation settings.
// Each choice has one word ("wheeled", "sphere"; "wheel", "axis", "vertical", "ir"; "flat",
// "basin"), listed once, in robot_words(), sensor_set_words() and environment_words(): hk-plant's
// flags take them through CLI11 transformers, records and benchmarks print them with to_string.

#include <cstdint>
#include <map>
#include <string>

namespace hk::plant {

enum class Robot { kWheeled, kSphere, kSnake };
// kWheelVelocity is the wheeled robot's only sensor set; the sphere has kAxis, kVertical or
// kInfrared (sphere_robot.hpp); the snake kJointAngles (snake_robot.hpp).
enum class SensorSet { kWheelVelocity, kAxis, kVertical, kInfrared, kJointAngles };
enum class Environment { kFlat, kBasin };

struct PlantConfig {
  Robot robot = Robot::kSphere;
  SensorSet sensors = SensorSet::kAxis;
  Environment environment = Environment::kFlat;
  double step_s = 0.01;       // physics step
  double sensor_noise = 0.0;  // amplitude a of uniform noise U(-a, a) added to every sensor value
  std::uint64_t seed = 1;     // seed of the sensor noise
  // Constants of ours that the paper does not give (the robustness table moves them):
  double shell_damping_Nms = 0.3;  // sphere: rolling damping torque -c omega (sphere_robot.hpp)
  double basin_curvature = 0.05;   // basin: k of z = k r^2, 1/m (terrain.hpp)
  int snake_segments = 11;         // snake: segments (snake_robot.hpp)
  int snake_axes = 1;              // snake: joint axes per joint, 1 or 2
  double snake_torque_Nm = 2.5;    // snake: a servo's largest torque (snake_robot.hpp)
};

// Word -> choice.
const std::map<std::string, Robot>& robot_words();
const std::map<std::string, SensorSet>& sensor_set_words();
const std::map<std::string, Environment>& environment_words();

// Throws std::invalid_argument naming the word and the choices.
Robot parse_robot(const std::string& word);
SensorSet parse_sensor_set(const std::string& word);
Environment parse_environment(const std::string& word);
std::string to_string(Robot robot);
std::string to_string(SensorSet sensors);
std::string to_string(Environment environment);

// Throws std::invalid_argument when the combination or a value is not valid: the wheeled robot
// has wheel-velocity sensors only, the sphere axis or infrared; 1e-4 <= step_s <= 0.05;
// 0 <= sensor_noise <= 1; 0 <= shell_damping_Nms <= 10; 0.01 <= basin_curvature <= 0.12 (up to
// 0.12 the bowl's centre of curvature at the bottom, 1 / (2 k), stays above a sphere on its rim at
// r = 5 m: paraboloid_basin.hpp's closest point is unique there); the snake senses its joint
// angles only ('joint'), with 3 to 21 segments, 1 or 2 axes per joint
// and 0.1 <= snake_torque_Nm <= 10.
void validate(const PlantConfig& config);

}  // namespace hk::plant
