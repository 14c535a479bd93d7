// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>

#include "hk/plant/plant.hpp"
#include "hk/plant/wheeled_robot.hpp"

using hk::plant::Plant;
using hk::plant::PlantConfig;

namespace {

PlantConfig wheeled() {
  PlantConfig c;
  c.robot = hk::plant::Robot::kWheeled;
  c.sensors = hk::plant::SensorSet::kWheelVelocity;
  return c;
}

void run(Plant& plant, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / plant.config().step_s));
  for (int i = 0; i < steps; ++i) plant.step();
}

double yaw(const hk::plant::Pose& p) {
  const auto& q = p.orientation;
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}

}  // namespace

TEST_CASE("EqualCommandsDriveStraight", "[plant][wheeled]") {
  // Up to the top speed: the robot once turned unstable above about 0.8 of it and spun in place.
  const double y = GENERATE(0.5, -0.3, 0.95, -0.95);
  Plant plant(wheeled());
  const double command[2] = {y, y};
  REQUIRE(plant.set_motors(command, 2) == hk::plant::MotorStatus::kApplied);
  run(plant, 2.0);  // accelerate
  const auto start = plant.pose();
  run(plant, 10.0);
  const auto end = plant.pose();
  const double speed = (end.position_m[0] - start.position_m[0]) / 10.0;
  const double expected = y * hk::plant::kWheelMaxSpeed_rad_s * hk::plant::kWheelRadius_m;
  INFO("speed " << speed << " m/s, expected " << expected << ", lateral "
                << end.position_m[1] - start.position_m[1]);
  // Within 10 %: the motors reach their target velocity, the wheels roll without much slip.
  CHECK(speed == Approx(expected).epsilon(0.1));
  CHECK(std::abs(end.position_m[1] - start.position_m[1]) < 0.05 * std::abs(expected) * 10.0);
  CHECK(std::abs(yaw(end)) < 0.05);
}

TEST_CASE("OppositeCommandsTurnOnTheSpot", "[plant][wheeled]") {
  Plant plant(wheeled());
  const double command[2] = {-0.5, 0.5};  // left (+y) back, right forward: counter-clockwise
  plant.set_motors(command, 2);
  run(plant, 3.0);
  const auto p = plant.pose();
  const double travelled = std::hypot(p.position_m[0], p.position_m[1]);
  // Wheel speed 1.5 m/s on a 0.35 m lever: yaw rate about +4.3 rad/s.
  INFO("yaw rate " << p.angular_velocity_rad_s[2] << " rad/s, travelled " << travelled << " m");
  CHECK(p.angular_velocity_rad_s[2] > 3.0);
  CHECK(travelled < 0.1);
}

TEST_CASE("WheelSensorsSettleToTheCommands", "[plant][wheeled]") {
  // Tolerance 0.05 (5 % of the full scale): the motor servo tracks its target velocity exactly
  // when the force bound is not reached, so what remains is contact jitter.
  Plant plant(wheeled());
  const double command[2] = {0.6, -0.2};
  plant.set_motors(command, 2);
  run(plant, 2.0);
  double x[2];
  plant.sense(x);
  INFO("sensors " << x[0] << ", " << x[1]);
  CHECK(x[0] == Approx(0.6).margin(0.05));
  CHECK(x[1] == Approx(-0.2).margin(0.05));
}
