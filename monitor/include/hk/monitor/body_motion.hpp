// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robot's motion from its ground truth (pose.csv): what the paper's rolling modes (Sec. 4.3,
// Fig. 3, 4) and the wheeled robot's rotations (Sec. 4.1, Fig. 1) are, measured physically.
//   body_angular_velocity  w_b = R(q)^T w: the angular velocity in body coordinates, rad/s
//                          (q = (w, x, y, z) the unit body-to-world quaternion, w in world
//                          coordinates)
//   heading_rad            the yaw of the body's x axis, in (-pi, pi], taken from the body y axis
//                          (the wheeled robot's axle: it stays level when the body pitches about
//                          it, where the x axis may point up and its yaw jump)
//   unwrap                 an angle series without its 2 pi jumps
//   rolling_modes          stretches of at least min_hold_s in which the mean body angular
//                          velocity of every window_s window is faster than min_speed_rad_s and
//                          points within max_angle_deg of the stretch's FIRST window (so an axis
//                          that drifts slowly is not one mode): the body rolls about one of its
//                          own axes. Windows are consecutive blocks of samples.
//   distinct_axes          how many of the modes' axes differ pairwise by more than min_angle_deg
//                          (as lines: rolling backwards about an axis is the same axis)
//   separate_modes         the modes that are new rolling periods: after a gap of min_gap_s
//                          without a mode, or about an axis more than min_angle_deg from the one
//                          before (an axis that drifts is cut into back-to-back pieces: one mode)
//   resting_stretches      stretches of at least min_hold_s in which every window's mean speed
//                          |w| is below max_speed_rad_s
//   speed_levels           how many modes' mean speeds differ pairwise by a factor > ratio
//   axis_fixity            over samples [from, to) turning faster than min_speed_rad_s: the
//                          largest eigenvalue of the second moment of w_b's direction (u u^T
//                          averaged, u = w_b / |w_b|): 1 when the body turns about one of its own
//                          axes (either way), 1/2 for axes spread evenly in a plane, 1/3 for axes
//                          spread evenly in space; 0 when no sample turns fast enough

#include <array>
#include <cstddef>
#include <vector>

namespace hk::monitor {

std::array<double, 3> body_angular_velocity(const double q[4], const double w_world[3]);
double heading_rad(const double q[4]);
std::vector<double> unwrap(const std::vector<double>& angle);

struct RollingMode {
  double start_s = 0, end_s = 0;
  std::array<double, 3> axis{};  // unit, body coordinates (of the first window)
  double speed_rad_s = 0;        // mean of the windows' |mean w_b|
  double duration_s() const { return end_s - start_s; }
};

struct RollingModeOptions {
  double window_s = 1.0;
  double min_speed_rad_s = 1.0;
  double max_angle_deg = 20.0;
  double min_hold_s = 30.0;
};

// t increasing at a fixed step; w_body[i] the body angular velocity at t[i].
std::vector<RollingMode> rolling_modes(const std::vector<double>& t,
                                       const std::vector<std::array<double, 3>>& w_body,
                                       const RollingModeOptions& options);
int distinct_axes(const std::vector<RollingMode>& modes, double min_angle_deg);
int separate_modes(const std::vector<RollingMode>& modes, double min_gap_s, double min_angle_deg);
int speed_levels(const std::vector<RollingMode>& modes, double ratio);
double axis_fixity(const std::vector<std::array<double, 3>>& w_body, std::size_t from,
                   std::size_t to, double min_speed_rad_s);

struct Stretch {
  double start_s = 0, end_s = 0;
  double duration_s() const { return end_s - start_s; }
};
std::vector<Stretch> resting_stretches(const std::vector<double>& t,
                                       const std::vector<std::array<double, 3>>& w, double window_s,
                                       double max_speed_rad_s, double min_hold_s);

}  // namespace hk::monitor
