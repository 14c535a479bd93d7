// SPDX-License-Identifier: Apache-2.0
// After construction and a warm-up, a plant step (motors, physics, sensors) allocates nothing:
// neither in our code (common/counting_allocator.cpp) nor inside ODE (its allocation handler).
#include <catch2/catch.hpp>

#include <ode/ode.h>

#include <cmath>
#include <cstdlib>

#include "common/counting_allocator.hpp"
#include "hk/plant/plant.hpp"

using hk::test::heap_allocations;

namespace {

long g_ode_allocations = 0;
void* ode_alloc(dsizeint size) {
  ++g_ode_allocations;
  return std::malloc(size);
}
void* ode_realloc(void* p, dsizeint, dsizeint size) {
  ++g_ode_allocations;
  return std::realloc(p, size);
}
void ode_free(void* p, dsizeint) { std::free(p); }

struct Combination {
  hk::plant::Robot robot;
  hk::plant::SensorSet sensors;
  hk::plant::Environment environment;
};

}  // namespace

TEST_CASE("PlantStepDoesNotAllocate", "[allocation][plant]") {
  dSetAllocHandler(ode_alloc);
  dSetReallocHandler(ode_realloc);
  dSetFreeHandler(ode_free);
  using hk::plant::Environment;
  using hk::plant::Robot;
  using hk::plant::SensorSet;
  const Combination c =
      GENERATE(Combination{Robot::kWheeled, SensorSet::kWheelVelocity, Environment::kFlat},
               Combination{Robot::kWheeled, SensorSet::kWheelVelocity, Environment::kBasin},
               Combination{Robot::kSphere, SensorSet::kAxis, Environment::kFlat},
               Combination{Robot::kSphere, SensorSet::kInfrared, Environment::kBasin},
               Combination{Robot::kSphere, SensorSet::kVertical, Environment::kBasin},
               Combination{Robot::kSnake, SensorSet::kJointAngles, Environment::kFlat});
  hk::plant::PlantConfig config;
  config.robot = c.robot;
  config.sensors = c.sensors;
  config.environment = c.environment;
  config.sensor_noise = 0.01;
  INFO(to_string(c.robot) << "/" << to_string(c.sensors) << "/" << to_string(c.environment));

  const long ode_before_construction = g_ode_allocations;
  const long heap_before_construction = heap_allocations();
  hk::plant::Plant plant(config);
  CHECK(g_ode_allocations > ode_before_construction);  // the counters see ODE's allocations
  CHECK(heap_allocations() > heap_before_construction);

  double y[64] = {0.5, -0.5, 0.3};  // the snake's ten joints: the rest at 0
  double x[64];
  // Warm-up: ODE sizes its step arena and contact memory on the first steps.
  for (int t = 0; t < 300; ++t) {
    plant.set_motors(y, static_cast<std::size_t>(plant.motors()));
    plant.step();
  }
  const long ode_before = g_ode_allocations;
  const long heap_before = heap_allocations();
  for (int t = 0; t < 2000; ++t) {
    y[0] = std::sin(0.01 * t);
    y[1] = std::cos(0.013 * t);
    plant.set_motors(y, static_cast<std::size_t>(plant.motors()));
    plant.step();
    plant.sense(x);
  }
  CHECK(g_ode_allocations - ode_before == 0);
  CHECK(heap_allocations() - heap_before == 0);
  CHECK(std::isfinite(x[0]));
}
