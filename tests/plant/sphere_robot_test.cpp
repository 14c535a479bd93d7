// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "hk/plant/plant.hpp"
#include "hk/plant/sphere_robot.hpp"

using hk::plant::Plant;
using hk::plant::PlantConfig;

namespace {

PlantConfig sphere(hk::plant::SensorSet sensors = hk::plant::SensorSet::kAxis,
                   hk::plant::Environment env = hk::plant::Environment::kFlat) {
  PlantConfig c;
  c.robot = hk::plant::Robot::kSphere;
  c.sensors = sensors;
  c.environment = env;
  return c;
}

void run(Plant& plant, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / plant.config().step_s));
  for (int i = 0; i < steps; ++i) plant.step();
}

// Column 2 of the rotation matrix of a unit quaternion (w, x, y, z): the body z axis in world.
std::array<double, 3> body_z(const hk::plant::Pose& p) {
  const auto& q = p.orientation;
  return {2 * (q[1] * q[3] + q[0] * q[2]), 2 * (q[2] * q[3] - q[0] * q[1]),
          1 - 2 * (q[1] * q[1] + q[2] * q[2])};
}

// Row 2 of the same rotation matrix: the world z axis in body coordinates, i.e. the z components
// of the body x, y and z axes (their projections on the world's vertical).
std::array<double, 3> world_z_in_body(const hk::plant::Pose& p) {
  const auto& q = p.orientation;
  return {2 * (q[1] * q[3] - q[0] * q[2]), 2 * (q[2] * q[3] + q[0] * q[1]),
          1 - 2 * (q[1] * q[1] + q[2] * q[2])};
}

}  // namespace

TEST_CASE("OffCentreMassRollsTheSphere", "[plant][sphere]") {
  // Shifting the x mass to +x moves the centre of mass ahead of the contact point: gravity rolls
  // the sphere towards +x (and, symmetrically, -y for the y mass to -y).
  const int axis = GENERATE(0, 1);
  const double sign = axis == 0 ? 1.0 : -1.0;
  Plant plant(sphere());
  double y[3] = {0, 0, 0};
  y[axis] = sign * 0.8;
  REQUIRE(plant.set_motors(y, 3) == hk::plant::MotorStatus::kApplied);
  run(plant, 1.0);
  const auto p = plant.pose();
  INFO("position " << p.position_m[0] << ", " << p.position_m[1] << ", " << p.position_m[2]);
  CHECK(sign * p.position_m[axis] > 0.1);
  CHECK(std::abs(p.position_m[1 - axis]) < 0.3 * std::abs(p.position_m[axis]));
  CHECK(p.position_m[2] == Approx(0.5).margin(0.02));  // still on the ground
}

TEST_CASE("AxisSensorIsTheBodyZAxisAsUnitVector", "[plant][sphere]") {
  Plant plant(sphere());
  double x[3];
  plant.sense(x);
  CHECK(x[0] == Approx(0.0).margin(1e-12));
  CHECK(x[2] == Approx(1.0));
  const double y[3] = {0.7, -0.5, 0.3};
  plant.set_motors(y, 3);
  for (int i = 0; i < 300; ++i) {
    plant.step();
    plant.sense(x);
    const auto z = body_z(plant.pose());
    REQUIRE(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) == Approx(1.0).epsilon(1e-9));
    for (int k = 0; k < 3; ++k) REQUIRE(x[k] == Approx(z[k]).margin(1e-9));
  }
  CHECK(x[2] < 0.99);  // it did turn
}

TEST_CASE("VerticalSensorIsTheBodyAxesProjectedOnTheWorldZAxis", "[plant][sphere]") {
  Plant plant(sphere(hk::plant::SensorSet::kVertical));
  REQUIRE(plant.sensors() == 3);
  double x[3];
  plant.sense(x);
  CHECK(x[0] == Approx(0.0).margin(1e-12));
  CHECK(x[1] == Approx(0.0).margin(1e-12));
  CHECK(x[2] == Approx(1.0));
  const double y[3] = {0.7, -0.5, 0.3};
  plant.set_motors(y, 3);
  double largest_difference_from_axis = 0.0;
  for (int i = 0; i < 300; ++i) {
    plant.step();
    plant.sense(x);
    const auto v = world_z_in_body(plant.pose());
    const auto z = body_z(plant.pose());
    REQUIRE(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) == Approx(1.0).epsilon(1e-9));
    for (int k = 0; k < 3; ++k) {
      REQUIRE(x[k] == Approx(v[k]).margin(1e-9));
      largest_difference_from_axis = std::max(largest_difference_from_axis, std::abs(x[k] - z[k]));
    }
    REQUIRE(x[2] == Approx(z[2]).margin(1e-12));  // R(2, 2) is in both
  }
  CHECK(x[2] < 0.99);                          // it did turn
  CHECK(largest_difference_from_axis > 0.05);  // and it is not the axis sensor
}

TEST_CASE("CentredMassesKeepTheSphereAtRest", "[plant][sphere]") {
  Plant plant(sphere());
  run(plant, 5.0);
  const auto p = plant.pose();
  CHECK(std::hypot(p.position_m[0], p.position_m[1]) < 0.01);
  CHECK(std::hypot(p.linear_velocity_m_s[0], p.linear_velocity_m_s[1]) < 0.01);
}

TEST_CASE("SliderServosReachTheirTargets", "[plant][sphere]") {
  // The shell is held still (kinematic) so that only the servo and gravity act on the masses.
  Plant plant(sphere());
  auto& robot = static_cast<hk::plant::SphereRobot&>(plant.robot());
  dBodySetKinematic(robot.shell());
  const double y[3] = {0.5, -0.5, 0.8};
  plant.set_motors(y, 3);
  run(plant, 3.0);
  INFO(robot.slider_position_m(0) << ", " << robot.slider_position_m(1) << ", "
                                  << robot.slider_position_m(2));
  // Unloaded sliders settle on their targets; the z slider carries the mass's weight, which the
  // leaky integral (steady state I = 2 e) holds with a static error m g / (3 kp) = 1.6 cm.
  const hk::plant::SliderServo servo;
  const double sag = 9.81 / (3 * servo.kp);
  CHECK(robot.slider_position_m(0) == Approx(0.125).margin(0.002));
  CHECK(robot.slider_position_m(1) == Approx(-0.125).margin(0.002));
  CHECK(robot.slider_position_m(2) == Approx(0.2 - sag).margin(0.002));
}
