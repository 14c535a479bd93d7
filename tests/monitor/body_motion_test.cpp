// SPDX-License-Identifier: Apache-2.0
// The physical measures of the rolling modes (body_motion.hpp) on synthetic motion: a body axis
// held, one that drifts, two axes, the same axis backwards, rest.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "hk/monitor/body_motion.hpp"

using namespace hk::monitor;

namespace {

constexpr double kPi = 3.141592653589793;

std::array<double, 4> about_z(double angle) {
  return {std::cos(angle / 2), 0, 0, std::sin(angle / 2)};
}

// Rotation a then b (world frame): q = b * a.
std::array<double, 4> compose(const std::array<double, 4>& b, const std::array<double, 4>& a) {
  return {b[0] * a[0] - b[1] * a[1] - b[2] * a[2] - b[3] * a[3],
          b[0] * a[1] + b[1] * a[0] + b[2] * a[3] - b[3] * a[2],
          b[0] * a[2] - b[1] * a[3] + b[2] * a[0] + b[3] * a[1],
          b[0] * a[3] + b[1] * a[2] - b[2] * a[1] + b[3] * a[0]};
}

// 50 samples a second of a body angular velocity of `speed` about the body axis at `angle_deg`
// in the body's xy plane, the angle moving by `drift_deg_s`.
void roll(std::vector<double>& t, std::vector<std::array<double, 3>>& w, double seconds,
          double speed, double angle_deg, double drift_deg_s = 0) {
  for (int i = 0; i < seconds * 50; ++i) {
    const double a = (angle_deg + drift_deg_s * i / 50.0) * kPi / 180;
    t.push_back(t.empty() ? 0.0 : t.back() + 0.02);
    w.push_back({speed * std::cos(a), speed * std::sin(a), 0});
  }
}

}  // namespace

TEST_CASE("BodyAngularVelocityIsTheWorldOneInBodyCoordinates", "[monitor][signatures]") {
  // Turned 90 degrees about z: body x is world y, body y is world -x.
  const auto q = about_z(kPi / 2);
  const double w_world[3] = {1, 0, 0};
  const auto w = body_angular_velocity(q.data(), w_world);
  CHECK(w[0] == Approx(0).margin(1e-12));
  CHECK(w[1] == Approx(-1));
  CHECK(w[2] == Approx(0).margin(1e-12));
}

TEST_CASE("HeadingIsTheYawAlsoWhenTheBodyPitches", "[monitor][signatures]") {
  CHECK(heading_rad(about_z(0.5).data()) == Approx(0.5));
  CHECK(heading_rad(about_z(-2.5).data()) == Approx(-2.5));
  // Pitched 100 degrees about its own y axis (the axle), then turned 30 degrees: the body x axis
  // points beyond the vertical, its yaw would read 30 - 180 degrees.
  const double p = 100 * kPi / 180;
  const std::array<double, 4> pitch{std::cos(p / 2), 0, std::sin(p / 2), 0};
  const auto q = compose(about_z(kPi / 6), pitch);
  CHECK(heading_rad(q.data()) == Approx(kPi / 6));
  const auto unwrapped = unwrap({3.0, -3.0, -2.0, 3.1, -3.1});
  CHECK(unwrapped[1] == Approx(2 * kPi - 3.0));
  CHECK(unwrapped[3] == Approx(3.1));
  CHECK(unwrapped.back() == Approx(2 * kPi - 3.1));
}

TEST_CASE("RollingModesHoldAnAxisFixedInTheBody", "[monitor][signatures]") {
  std::vector<double> t;
  std::vector<std::array<double, 3>> w;
  roll(t, w, 40, 2.0, 0);    // about body x
  roll(t, w, 10, 0.2, 0);    // too slow: no mode
  roll(t, w, 35, -3.0, 0);   // about body x backwards: the same axis
  roll(t, w, 45, 1.5, 90);   // about body y
  roll(t, w, 20, 2.0, 180);  // too short
  const auto modes = rolling_modes(t, w, RollingModeOptions{});
  REQUIRE(modes.size() == 3);
  CHECK(modes[0].duration_s() == Approx(40).margin(1.0));
  CHECK(modes[0].speed_rad_s == Approx(2.0));
  CHECK(modes[1].axis[0] == Approx(-1));
  CHECK(modes[2].axis[1] == Approx(1));
  CHECK(distinct_axes(modes, 45) == 2);
  CHECK(speed_levels(modes, 1.5) == 2);  // 1.5 and 2 are one level, 3 another
}

TEST_CASE("RollingModesCompareWithTheModesFirstWindow", "[monitor][signatures]") {
  // The axis turns 1 degree a second for 120 s: each window is within 20 degrees of the one
  // before, but not of the mode's first, so no stretch longer than 21 s is one mode.
  std::vector<double> t;
  std::vector<std::array<double, 3>> w;
  roll(t, w, 120, 2.0, 0, 1.0);
  CHECK(rolling_modes(t, w, RollingModeOptions{}).empty());
  RollingModeOptions shorter;
  shorter.min_hold_s = 15;
  const auto modes = rolling_modes(t, w, shorter);
  REQUIRE(modes.size() >= 5);
  for (const auto& m : modes) CHECK(m.duration_s() <= 22);
}

TEST_CASE("RestingStretchesAreSlowForLongEnough", "[monitor][signatures]") {
  std::vector<double> t;
  std::vector<std::array<double, 3>> w;
  roll(t, w, 30, 2.0, 0);
  roll(t, w, 15, 0.1, 0);
  roll(t, w, 30, 2.0, 0);
  roll(t, w, 5, 0.1, 0);
  roll(t, w, 10, 2.0, 0);
  const auto rests = resting_stretches(t, w, 1.0, 0.3, 10.0);
  REQUIRE(rests.size() == 1);
  CHECK(rests[0].start_s == Approx(30).margin(0.05));
  CHECK(rests[0].duration_s() == Approx(15).margin(0.05));
}

TEST_CASE("AxisFixityIsOneForAFixedBodyAxisAndFallsAsItWanders", "[monitor][signatures]") {
  std::vector<double> t;
  std::vector<std::array<double, 3>> w;
  roll(t, w, 20, 4.0, 30);       // about one body axis
  roll(t, w, 20, -4.0, 30);      // the same axis backwards: still that axis
  roll(t, w, 20, 4.0, 0, 18.0);  // the axis turning through 360 degrees in the xy plane
  roll(t, w, 20, 0.5, 90);       // too slow to count
  CHECK(axis_fixity(w, 0, 2000, 1.0) == Approx(1.0).margin(1e-12));
  CHECK(axis_fixity(w, 2000, 3000, 1.0) == Approx(0.5).margin(0.01));
  CHECK(axis_fixity(w, 3000, 4000, 1.0) == 0.0);
  // Half the samples about the fixed axis, half spread in the plane: between the two.
  const double mixed = axis_fixity(w, 1000, 3000, 1.0);
  CHECK(mixed > 0.6);
  CHECK(mixed < 0.9);
  // Axes spread evenly in space: the six directions of the body axes, as lines, give 1/3.
  const std::vector<std::array<double, 3>> spread = {{2, 0, 0},  {0, 2, 0},  {0, 0, 2},
                                                     {-2, 0, 0}, {0, -2, 0}, {0, 0, -2}};
  CHECK(axis_fixity(spread, 0, spread.size(), 1.0) == Approx(1.0 / 3.0).margin(1e-12));
  CHECK(axis_fixity(spread, 0, 100, 1.0) == Approx(1.0 / 3.0).margin(1e-12));  // to past the end
}
