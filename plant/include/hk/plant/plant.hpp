// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulated plant: one robot on one terrain in its own ODE world, stepped at a fixed physics
// step. The API a daemon or a test drives:
//   set_motors(y) -> step() ... step() -> sense(x), pose()
// Motor values are validated (length, finite) and clamped to [-1, 1]; a rejected vector changes
// nothing. Sensor noise, when configured, is uniform U(-a, a) from a generator seeded with
// config.seed. The same configuration and the same motor sequence give bit-identical sensor
// sequences. step(), sense() and set_motors() do not allocate.
//
// Start poses: the robot stands at the origin, at the bottom of the basin or on the plane.

#include <cstddef>
#include <memory>
#include <random>
#include <string>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant_config.hpp"
#include "hk/plant/robot_body.hpp"
#include "hk/plant/terrain.hpp"

namespace hk::plant {

enum class MotorStatus { kApplied, kWrongLength, kNotFinite };

// A one-line description of a rejection, for logs (allocates; not for the hot path).
std::string describe(MotorStatus status, std::size_t count, int expected);
// Whether a motor frame from the wire could be applied (length `expected`, every value finite);
// else false with the reason in `reason` ("expected 3 motor values, got 2"). No allocation.
bool check_motors(const double* y, std::size_t count, int expected, char* reason, std::size_t size);

class Plant {
 public:
  // Throws std::invalid_argument when the configuration is not valid (see validate()).
  explicit Plant(const PlantConfig& config);
  ~Plant();

  int sensors() const { return robot_->sensors(); }
  int motors() const { return robot_->motors(); }
  const PlantConfig& config() const { return config_; }

  MotorStatus set_motors(const double* y, std::size_t count);
  // The safe state: every motor value 0 (wheels stopped, masses centred).
  void set_safe_motors();

  // One physics step of config.step_s.
  void step();
  // Writes sensors() values (noise included).
  void sense(double* x);
  Pose pose() const { return robot_->pose(); }
  double time_s() const { return world_.time_s(); }

  // The robot and world, for tests that need to look inside.
  RobotBody& robot() { return *robot_; }
  OdeWorld& world() { return world_; }

 private:
  PlantConfig config_;
  OdeWorld world_;
  Terrain terrain_;
  std::unique_ptr<RobotBody> robot_;
  std::mt19937_64 rng_;
};

}  // namespace hk::plant
