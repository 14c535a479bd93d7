// SPDX-License-Identifier: Apache-2.0
// The plant constants and timings the experiments rely on, each by the behaviour it produces: the
// sphere's rolling losses, its rest in the basin, noise on every sensor, the simulated time.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant.hpp"
#include "hk/plant/sphere_robot.hpp"
#include "hk/plant/terrain.hpp"

using hk::plant::Plant;
using hk::plant::PlantConfig;

namespace {

PlantConfig sphere(hk::plant::Environment env = hk::plant::Environment::kFlat) {
  PlantConfig c;
  c.robot = hk::plant::Robot::kSphere;
  c.sensors = hk::plant::SensorSet::kAxis;
  c.environment = env;
  return c;
}

void run(Plant& plant, double seconds) {
  for (int i = 0; i < std::lround(seconds / plant.config().step_s); ++i) plant.step();
}

double speed(const hk::plant::Pose& p) {
  const auto& v = p.linear_velocity_m_s;
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

namespace {

// Drives the sphere for 5 s with the masses ahead of its rolling axis (about its y axis), then
// centres them: the seconds until it rolls slower than 0.05 m/s (-1: not within `limit_s`).
double rollout_s(double shell_damping_Nms, double limit_s) {
  PlantConfig c = sphere();
  c.shell_damping_Nms = shell_damping_Nms;
  Plant plant(c);
  for (int i = 0; i < 500; ++i) {
    const auto& q = plant.pose().orientation;
    // World x components of the body x and z axes (first row of R(q)).
    const double bx = 1 - 2 * (q[2] * q[2] + q[3] * q[3]);
    const double bz = 2 * (q[1] * q[3] + q[0] * q[2]);
    const double ahead[3] = {0.8 * bx, 0, 0.8 * bz};
    plant.set_motors(ahead, 3);
    plant.step();
  }
  const double rolling = speed(plant.pose());
  INFO("rolling at " << rolling << " m/s");
  REQUIRE(rolling > 0.5);
  plant.set_safe_motors();
  for (int i = 1; i <= std::lround(limit_s / c.step_s); ++i) {
    plant.step();
    if (speed(plant.pose()) < 0.05) return i * c.step_s;
  }
  return -1;
}

}  // namespace

TEST_CASE("ARollingSphereRollsOutInTheDocumentedTime", "[plant][sphere]") {
  // The shell's rolling damping (0.3 N m s) and rolling friction bring it below 0.05 m/s within
  // 4 to 12 s; without the damping it rolls on for 30 s; doubled, it stops sooner.
  const double stopped_after = rollout_s(hk::plant::kShellDamping_Nms, 30.0);
  INFO("below 0.05 m/s after " << stopped_after << " s");
  CHECK(stopped_after > 4.0);
  CHECK(stopped_after < 12.0);
  CHECK(rollout_s(0.0, 30.0) < 0);
  const double doubled = rollout_s(2 * hk::plant::kShellDamping_Nms, 30.0);
  CHECK(doubled > 0);
  CHECK(doubled < 0.8 * stopped_after);
}

TEST_CASE("TheBasinCurvatureShapesTheBowlAndIsBounded", "[plant][basin]") {
  // With k = 0.1 the bowl is twice as steep: at r = 2 m it is 0.4 m high, and the +x IR sensor of
  // a sphere 0.5 m above the wall at r = 2 m sees the wall where z = k r^2 says.
  const double k = 0.1;
  CHECK(hk::plant::Terrain::height_m(hk::plant::Environment::kBasin, 2.0, 0.0, k) == Approx(0.4));
  hk::plant::OdeWorld world(0.01);
  hk::plant::Terrain basin(world, hk::plant::Environment::kBasin, k);
  const double z = hk::plant::Terrain::height_m(hk::plant::Environment::kBasin, 2.0, 0, k) + 0.5;
  hk::plant::SphereRobot robot(world, {2.0, 0, z}, hk::plant::SensorSet::kInfrared, basin.geom());
  double x[6];
  robot.sense(x);
  const double wall_r = std::sqrt(z / k);  // 2.958 m: 0.458 m ahead of the sensor at r = 2.5 m
  CHECK(x[0] == Approx(std::pow((1.5 - (wall_r - 2.5)) / 1.5, 1.5)).margin(1e-9));
  PlantConfig c = sphere(hk::plant::Environment::kBasin);
  for (double bad : {0.0, 0.005, 0.13, -1.0}) {
    c.basin_curvature = bad;
    CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  }
  c.basin_curvature = 0.05;
  for (double bad : {-0.1, 10.5}) {
    c.shell_damping_Nms = bad;
    CHECK_THROWS_AS(hk::plant::validate(c), std::invalid_argument);
  }
}

TEST_CASE("TheSphereRestsOnTheBasinBottomWhereTheGeometrySays", "[plant][basin]") {
  // The bottom of z = k r^2 is at the origin: the shell's centre rests one radius above it.
  Plant plant(sphere(hk::plant::Environment::kBasin));
  run(plant, 5.0);
  const auto p = plant.pose();
  INFO("rests at " << p.position_m[0] << ", " << p.position_m[1] << ", " << p.position_m[2]);
  CHECK(std::abs(p.position_m[0]) < 0.005);
  CHECK(std::abs(p.position_m[1]) < 0.005);
  CHECK(p.position_m[2] == Approx(hk::plant::kSphereDiameter_m / 2).margin(0.005));
  CHECK(speed(p) < 0.01);
}

TEST_CASE("SensorNoiseReachesEverySensor", "[plant]") {
  const auto sensors = GENERATE(hk::plant::SensorSet::kAxis, hk::plant::SensorSet::kVertical,
                                hk::plant::SensorSet::kInfrared);
  PlantConfig quiet = sphere();
  quiet.sensors = sensors;
  PlantConfig noisy = quiet;
  noisy.sensor_noise = 0.1;
  Plant a(quiet), b(noisy);
  const int n = a.sensors();
  std::vector<double> xa(n), xb(n), lo(n, 1.0), hi(n, -1.0);
  for (int k = 0; k < 500; ++k) {
    a.sense(xa.data());
    b.sense(xb.data());
    for (int i = 0; i < n; ++i) {
      const double d = xb[i] - xa[i];
      REQUIRE(std::abs(d) <= 0.1);
      lo[i] = std::min(lo[i], d);
      hi[i] = std::max(hi[i], d);
    }
    a.step();
    b.step();
  }
  // Uniform in [-0.1, 0.1] on every channel: over 500 draws each spans most of the range.
  for (int i = 0; i < n; ++i) {
    INFO("sensor " << i << ": noise in [" << lo[i] << ", " << hi[i] << "]");
    CHECK(lo[i] < -0.09);
    CHECK(hi[i] > 0.09);
  }
}

TEST_CASE("SimulatedTimeIsStepsTimesTheStep", "[plant]") {
  const double step = GENERATE(0.01, 0.005);
  PlantConfig c = sphere();
  c.step_s = step;
  Plant plant(c);
  for (int i = 0; i < 1234; ++i) plant.step();
  CHECK(plant.time_s() == Approx(1234 * step).epsilon(1e-12));
}
