// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>

#include "hk/plant/infrared_sensors.hpp"
#include "hk/plant/plant.hpp"
#include "hk/plant/sphere_robot.hpp"
#include "hk/plant/terrain.hpp"

TEST_CASE("InfraredReadsZeroWithNothingInRange", "[plant][infrared]") {
  // Lifted 5 m above the plane, every ray (1.5 m) ends in the air.
  hk::plant::OdeWorld world(0.01);
  hk::plant::Terrain ground(world, hk::plant::Environment::kFlat);
  hk::plant::SphereRobot robot(world, {0, 0, 5.0}, hk::plant::SensorSet::kInfrared, ground.geom());
  double x[6];
  robot.sense(x);
  for (double v : x) CHECK(v == 0.0);
}

TEST_CASE("InfraredGrowsMonotonicallyTowardsTheSurface", "[plant][infrared]") {
  // The -z sensor looks straight down from the bottom of the shell; the others see nothing.
  hk::plant::OdeWorld world(0.01);
  hk::plant::Terrain ground(world, hk::plant::Environment::kFlat);
  hk::plant::SphereRobot robot(world, {0, 0, 0.5}, hk::plant::SensorSet::kInfrared, ground.geom());
  double previous = -1.0;
  for (int tenths = 16; tenths >= 0; --tenths) {
    const double gap = 0.1 * tenths;  // distance from the sensor to the plane
    dBodySetPosition(robot.shell(), 0, 0, 0.5 + gap);
    double x[6];
    robot.sense(x);
    INFO("gap " << gap << ": " << x[5]);
    const double expected = gap >= 1.5 ? 0.0 : std::pow((1.5 - gap) / 1.5, 1.5);
    CHECK(x[5] == Approx(expected).margin(1e-9));
    CHECK(x[5] >= previous);
    if (gap < 1.5) CHECK(x[5] > previous);
    previous = x[5];
    for (int i = 0; i < 5; ++i) CHECK(x[i] == 0.0);
  }
  CHECK(previous == Approx(1.0));
}

TEST_CASE("InfraredSeesTheBasinWall", "[plant][infrared][basin]") {
  // Centre at r = 3 m, 0.95 m up: the wall reaches that height at r = 4.359 m, so the +x sensor
  // (starting at r = 3.5) sees it 0.859 m ahead; the -x sensor (at r = 2.5) would meet the far
  // wall 6.859 m away, beyond its 1.5 m range.
  hk::plant::OdeWorld world(0.01);
  hk::plant::Terrain basin(world, hk::plant::Environment::kBasin);
  const double z = hk::plant::Terrain::height_m(hk::plant::Environment::kBasin, 3.0, 0) + 0.5;
  hk::plant::SphereRobot robot(world, {3.0, 0, z}, hk::plant::SensorSet::kInfrared, basin.geom());
  double x[6];
  robot.sense(x);
  INFO("+x " << x[0] << ", -x " << x[1] << ", -z " << x[5]);
  const double wall_r = std::sqrt(z / hk::plant::kBasinCurvature);
  CHECK(x[0] == Approx(std::pow((1.5 - (wall_r - 3.5)) / 1.5, 1.5)).margin(1e-9));
  CHECK(x[1] == 0.0);
  CHECK(x[5] > 0.9);  // the ground just below
}

TEST_CASE("BasinShapeIsTheDocumentedParaboloid", "[plant][basin]") {
  using hk::plant::Environment;
  CHECK(hk::plant::Terrain::height_m(Environment::kBasin, 0, 0) == 0.0);
  CHECK(hk::plant::Terrain::height_m(Environment::kBasin, 2.0, 0) == Approx(0.2));
  CHECK(hk::plant::Terrain::height_m(Environment::kBasin, 0, -3.0) == Approx(0.45));
  CHECK(hk::plant::Terrain::height_m(Environment::kBasin, 5.0, 0) == Approx(1.25));  // rim
  CHECK(hk::plant::Terrain::height_m(Environment::kBasin, 6.0, 0) == Approx(1.25));  // plateau
  CHECK(hk::plant::Terrain::height_m(Environment::kFlat, 2.0, 1.0) == 0.0);
}

TEST_CASE("SphereReleasedOnTheBasinWallSettlesAtTheBottom", "[plant][basin]") {
  hk::plant::OdeWorld world(0.01);
  hk::plant::Terrain basin(world, hk::plant::Environment::kBasin);
  // Released at rest on the wall, 1.8 m out (0.49 m up); masses centred.
  const double r0 = 1.8;
  const double z0 =
      hk::plant::Terrain::height_m(hk::plant::Environment::kBasin, r0, 0) + 0.5 + 0.02;
  hk::plant::SphereRobot robot(world, {r0, 0, z0}, hk::plant::SensorSet::kAxis, basin.geom());
  const double centred[3] = {0, 0, 0};
  robot.command(centred);
  double max_r_late = 0.0;
  bool crossed = false;
  for (int i = 0; i < 6000; ++i) {  // 60 s; it rests after about 40 s
    robot.before_step(0.01);
    world.step();
    const auto p = robot.pose();
    if (p.position_m[0] < 0) crossed = true;
    if (i >= 5000) max_r_late = std::max(max_r_late, std::hypot(p.position_m[0], p.position_m[1]));
  }
  const auto p = robot.pose();
  INFO("final position " << p.position_m[0] << ", " << p.position_m[1] << ", " << p.position_m[2]
                         << "; max radius in the last 10 s " << max_r_late);
  CHECK(crossed);            // it rolled down and through the bottom
  CHECK(max_r_late < 0.05);  // and came to rest there
  CHECK(p.position_m[2] == Approx(0.5).margin(0.03));
}
