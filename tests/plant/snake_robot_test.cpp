// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant.hpp"
#include "hk/plant/snake_robot.hpp"
#include "hk/plant/terrain.hpp"

using hk::plant::Plant;
using hk::plant::PlantConfig;

namespace {

PlantConfig snake(int segments = 11, int axes = 1) {
  PlantConfig c;
  c.robot = hk::plant::Robot::kSnake;
  c.sensors = hk::plant::SensorSet::kJointAngles;
  c.snake_segments = segments;
  c.snake_axes = axes;
  return c;
}

constexpr double kPi = 3.14159265358979323846;

// A travelling wave of bending from head to tail: joint k at 0.8 sin(2 pi f t - 2 pi k / 8).
void wave(double t, int joints, double* y) {
  for (int k = 0; k < joints; ++k) y[k] = 0.8 * std::sin(2 * kPi * 0.5 * t - 2 * kPi * k / 8.0);
}

double centre_x(const hk::plant::SnakeRobot& s) {
  double x = 0;
  for (int i = 0; i < s.segments(); ++i) x += s.segment_pose(i).position_m[0];
  return x / s.segments();
}

// The body's centre moves this far along +x (the head's side) in `seconds` of the wave.
double travel(bool isotropic, double seconds) {
  hk::plant::OdeWorld world(0.01);
  const hk::plant::Terrain ground(world, hk::plant::Environment::kFlat, 0.05);
  hk::plant::SnakeRobot s(world, 11, 1, 0, 0, 0, isotropic);
  std::vector<double> y(10);
  const double start = centre_x(s);
  for (int step = 0; step * 0.01 < seconds; ++step) {
    if (step % 2 == 0) {
      wave(step * 0.01, 10, y.data());
      s.command(y.data());
    }
    s.before_step(0.01);
    world.step();
  }
  return centre_x(s) - start;
}

}  // namespace

TEST_CASE("TheSnakesServosReachTheirTargets", "[plant][snake]") {
  // A short chain: each servo within 0.03 of its target. A long one bends against the ground's
  // friction, which the servos' limited torque (2.5 N m) does not always overcome: within 0.15.
  const int segments = GENERATE(3, 11);
  const int axes = GENERATE(1, 2);
  Plant plant(snake(segments, axes));
  REQUIRE(plant.motors() == (segments - 1) * axes);
  REQUIRE(plant.sensors() == (segments - 1) * axes);
  std::vector<double> y(static_cast<std::size_t>(plant.motors()));
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = (k % 2 == 0 ? 0.5 : -0.3);
  REQUIRE(plant.set_motors(y.data(), y.size()) == hk::plant::MotorStatus::kApplied);
  for (int i = 0; i < 300; ++i) plant.step();
  std::vector<double> x(y.size());
  plant.sense(x.data());
  for (std::size_t k = 0; k < x.size(); ++k) {
    INFO(segments << " segments, axis " << k << " of " << axes << " per joint: " << x[k]);
    CHECK(std::abs(x[k] - y[k]) < (segments == 3 ? 0.03 : 0.15));
  }
}

TEST_CASE("ATravellingWaveMovesTheSnakeHeadFirstOnlyWithItsScales", "[plant][snake]") {
  const double scales = travel(false, 20.0);
  const double isotropic = travel(true, 20.0);
  INFO("20 s of the wave: " << scales << " m with scales, " << isotropic << " m isotropic");
  CHECK(scales > 0.5);
  CHECK(std::abs(isotropic) < 0.25 * scales);
}

TEST_CASE("TheSnakeIsDeterministic", "[plant][snake]") {
  Plant a(snake()), b(snake());
  std::vector<double> y(10), xa(10), xb(10);
  for (int step = 0; step < 500; ++step) {
    wave(step * 0.01, 10, y.data());
    a.set_motors(y.data(), 10);
    b.set_motors(y.data(), 10);
    a.step();
    b.step();
  }
  a.sense(xa.data());
  b.sense(xb.data());
  CHECK(xa == xb);
  CHECK(a.pose().position_m == b.pose().position_m);
}

TEST_CASE("TheSnakeIsValidatedWithItsJointSensors", "[plant][snake]") {
  PlantConfig c = snake();
  c.sensors = hk::plant::SensorSet::kAxis;
  CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  c = snake(2);
  CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  c = snake(22);
  CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  c = snake(11, 3);
  CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  PlantConfig sphere;
  sphere.sensors = hk::plant::SensorSet::kJointAngles;
  CHECK_THROWS_AS(hk::plant::validate(sphere), std::invalid_argument);
  CHECK_NOTHROW(hk::plant::validate(snake(21, 2)));
  for (double bad : {0.05, 10.5, -1.0}) {
    c = snake();
    c.snake_torque_Nm = bad;
    CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  }
}

TEST_CASE("AWeakerServoYieldsMoreToTheGround", "[plant][snake]") {
  // The servos' torque limit (--snake-torque) is what lets the ground and the body push back on a
  // long chain: 10 s of the travelling wave, followed less closely with a tenth of the torque.
  const auto mean_error = [](double torque_Nm) {
    PlantConfig c = snake(21);
    c.snake_torque_Nm = torque_Nm;
    Plant plant(c);
    std::vector<double> y(static_cast<std::size_t>(plant.motors())), x(y.size());
    double error = 0;
    for (int i = 0; i < 1000; ++i) {
      wave(0.01 * i, plant.motors(), y.data());
      plant.set_motors(y.data(), y.size());
      plant.step();
      plant.sense(x.data());
      for (std::size_t k = 0; k < x.size(); ++k) error += std::abs(x[k] - y[k]);
    }
    return error / (1000.0 * x.size());
  };
  const double strong = mean_error(2.5), weak = mean_error(0.25);
  INFO("mean servo error: " << strong << " at 2.5 N m, " << weak << " at 0.25 N m");
  CHECK(weak > 2 * strong);
}

TEST_CASE("TheStraightSnakeStaysOnItsBellyAndInPlaceUnderMotorNoise", "[plant][snake]") {
  // Five minutes of small random targets (0.05 rad, the controller's motor noise with learning
  // off): every segment's vertical axis stays within 10 degrees of the world's. A chain of round
  // segments (capsules, the first version) rolled over sideways like a log under this noise.
  // And the body nearly stays where it is. Created head to tail, quick-step's bias made it creep
  // head first (0.23 to 0.24 m in three seeds; snake_robot.cpp); created middle last, 0.015 to
  // 0.028 m, still head first (ODE's exact stepper: 0.002 to 0.007 m). A guard against the old
  // creep, not a proof of none.
  hk::plant::OdeWorld world(0.01);
  const hk::plant::Terrain ground(world, hk::plant::Environment::kFlat, 0.05);
  hk::plant::SnakeRobot s(world, 11, 1, 0, 0, 0);
  const double start_x = centre_x(s);
  std::vector<double> y(10);
  unsigned noise = 2024;
  double lowest = 1;
  for (int step = 0; step < 30000; ++step) {
    if (step % 2 == 0) {
      for (double& v : y) {
        noise = noise * 1103515245u + 12345u;
        v = 0.05 * (static_cast<double>((noise >> 8) % 2001) / 1000.0 - 1.0);
      }
      s.command(y.data());
    }
    s.before_step(0.01);
    world.step();
    if (step % 50 != 0) continue;
    for (int i = 0; i < s.segments(); ++i) {
      const auto& q = s.segment_pose(i).orientation;                   // w, x, y, z
      lowest = std::min(lowest, 1 - 2 * (q[1] * q[1] + q[2] * q[2]));  // body z . world z
    }
  }
  INFO("lowest cosine of a segment's tilt: " << lowest);
  CHECK(lowest > std::cos(10 * kPi / 180));
  INFO("the centre moved " << centre_x(s) - start_x << " m along the chain");
  CHECK(std::abs(centre_x(s) - start_x) < 0.06);
}
