// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "hk/plant/paraboloid_basin.hpp"

using hk::plant::Paraboloid;

namespace {

const Paraboloid kBowl{0.15, 3.0};

// Brute force: the smallest distance from p to the surface over a fine radial grid in the plane
// through p and the axis.
double brute_force_distance(const double p[3]) {
  const double rho = std::hypot(p[0], p[1]);
  double best = 1e9;
  for (int i = -60000; i <= 60000; ++i) {
    const double s = i * 1e-4;  // signed radius along the plane through the axis
    best = std::min(best, std::hypot(s - rho, kBowl.height_m(s) - p[2]));
  }
  return best;
}

}  // namespace

TEST_CASE("ClosestPointMatchesBruteForce", "[plant][basin]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-4.0, 4.0), up(0.0, 1.5);
  for (int i = 0; i < 40; ++i) {
    const double p[3] = {xy(rng), xy(rng), 0.0};
    const double point[3] = {p[0], p[1], kBowl.height_m(std::hypot(p[0], p[1])) + up(rng)};
    double surface[3];
    const double d = kBowl.closest_point(point, surface);
    INFO("at " << point[0] << ", " << point[1] << ", " << point[2]);
    CHECK(d == Approx(brute_force_distance(point)).margin(1e-4));
    CHECK(surface[2] == Approx(kBowl.height_m(std::hypot(surface[0], surface[1]))).margin(1e-9));
    CHECK(std::hypot(point[0] - surface[0], point[1] - surface[1], point[2] - surface[2]) ==
          Approx(d).margin(1e-9));
  }
  const double below[3] = {1.0, 0.0, 0.0};
  double surface[3];
  CHECK(kBowl.closest_point(below, surface) < 0);
}

TEST_CASE("RayHitsTheBowlAndThePlateau", "[plant][basin]") {
  // Straight down from (1, 0, 2): the bowl at height 0.15.
  const double p[3] = {1.0, 0.0, 2.0};
  const double down[3] = {0.0, 0.0, -1.0};
  CHECK(kBowl.ray_hit(p, down, 5.0) == Approx(2.0 - 0.15));
  CHECK(kBowl.ray_hit(p, down, 1.0) < 0);  // out of range
  // Horizontally from the centre at height 0.6: the wall at r = 2.
  const double q[3] = {0.0, 0.0, 0.6};
  const double out[3] = {0.0, 1.0, 0.0};
  CHECK(kBowl.ray_hit(q, out, 5.0) == Approx(2.0));
  // Down onto the plateau at r = 4.
  const double r[3] = {4.0, 0.0, 3.0};
  CHECK(kBowl.ray_hit(r, down, 5.0) == Approx(3.0 - 1.35));
  // Up and away: nothing.
  const double upward[3] = {0.0, 0.0, 1.0};
  CHECK(kBowl.ray_hit(q, upward, 5.0) < 0);
}
