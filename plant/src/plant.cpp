// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hk/plant/snake_robot.hpp"
#include "hk/plant/sphere_robot.hpp"
#include "hk/plant/wheeled_robot.hpp"

namespace hk::plant {
namespace {

constexpr int kMaxMotors = 64;  // the snake's 2 x 20 at most

const PlantConfig& validated(const PlantConfig& config) {
  validate(config);
  return config;
}

std::unique_ptr<RobotBody> make_robot(const PlantConfig& config, OdeWorld& world,
                                      const Terrain& terrain) {
  const double ground = Terrain::height_m(config.environment, 0.0, 0.0, config.basin_curvature);
  if (config.robot == Robot::kWheeled) {
    return std::make_unique<WheeledRobot>(world, 0.0, 0.0, ground);
  }
  if (config.robot == Robot::kSnake) {
    return std::make_unique<SnakeRobot>(world, config.snake_segments, config.snake_axes, 0.0, 0.0,
                                        ground, false, config.snake_torque_Nm);
  }
  return std::make_unique<SphereRobot>(
      world, std::array<double, 3>{0.0, 0.0, ground + kSphereDiameter_m / 2}, config.sensors,
      terrain.geom(), config.shell_damping_Nms);
}

}  // namespace

std::string describe(MotorStatus status, std::size_t count, int expected) {
  switch (status) {
    case MotorStatus::kApplied:
      return "applied";
    case MotorStatus::kWrongLength:
      return "expected " + std::to_string(expected) + " motor values, got " + std::to_string(count);
    case MotorStatus::kNotFinite:
      break;
  }
  return "a motor value is not a finite number";
}

bool check_motors(const double* y, std::size_t count, int expected, char* reason,
                  std::size_t size) {
  if (count != static_cast<std::size_t>(expected)) {
    std::snprintf(reason, size, "expected %d motor values, got %zu", expected, count);
    return false;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(y[i])) {
      std::snprintf(reason, size, "y[%zu] is not finite", i);
      return false;
    }
  }
  return true;
}

Plant::Plant(const PlantConfig& config)
    : config_(validated(config)),
      world_(config.step_s),
      terrain_(world_, config.environment, config.basin_curvature),
      robot_(make_robot(config, world_, terrain_)),
      rng_(config.seed) {
  set_safe_motors();
}

Plant::~Plant() = default;

MotorStatus Plant::set_motors(const double* y, std::size_t count) {
  if (count != static_cast<std::size_t>(motors())) return MotorStatus::kWrongLength;
  std::array<double, kMaxMotors> clamped{};
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(y[i])) return MotorStatus::kNotFinite;
    clamped[i] = std::clamp(y[i], -1.0, 1.0);
  }
  robot_->command(clamped.data());
  return MotorStatus::kApplied;
}

void Plant::set_safe_motors() {
  const std::array<double, kMaxMotors> zero{};
  robot_->command(zero.data());
}

void Plant::step() {
  robot_->before_step(config_.step_s);
  world_.step();
}

void Plant::sense(double* x) {
  robot_->sense(x);
  if (config_.sensor_noise > 0.0) {
    std::uniform_real_distribution<double> noise(-config_.sensor_noise, config_.sensor_noise);
    for (int i = 0; i < sensors(); ++i) x[i] += noise(rng_);
  }
}

}  // namespace hk::plant
