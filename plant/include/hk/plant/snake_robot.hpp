// SPDX-License-Identifier: Apache-2.0
#pragma once
// A snake: a chain of N segments on the ground, for the paper's claim about high dimensions
// ("up to 20 independent motors ... the snake robots, where collective modes are excited").
// Geometry (ours; the lpzrobots snakes are chains of the same kind, their numbers not taken):
//   segment i (0 = head, at +x) a box 0.2 m along the chain, 0.08 m wide and 0.05 m high, 0.25 kg,
//   with a flat belly (round segments, capsules, let the straight chain roll over sideways like
//   a log under the motor noise alone: it did, by 0.4 m in 5 s); centres 0.21 m apart along x,
//   resting on the ground (z = 0.025 m);
//   joint i between segments i and i + 1 (N - 1 joints) at the middle of their 1 cm gap:
//     axes 1: a hinge about the world vertical (z): the chain bends in the ground's plane;
//     axes 2: a universal joint, first axis z, second the chain's horizontal normal (y): it also
//             lifts (2 (N - 1) motors: N = 11 gives 20).
//   motors  y_k in [-1, 1]: target angle y_k * 1.0 rad of joint axis k (k = joint * axes + axis),
//           held by an angle servo: the joint motor's velocity 20 (target - angle) rad/s, at most
//           4 rad/s, with torque at most 2.5 N m (the plant's --snake-torque; limited: the servo
//           yields to the ground); stops at +-1.2 rad
//   sensors x_k = measured angle of joint axis k / 1.0 rad (what the lpzrobots snakes read)
// Skin: anisotropic friction like a snake's scales: along a segment mu 0.1, across 1.0 (times
// the ground's 0.8), so that a travelling wave of bending pushes the body forward (lateral
// undulation); with isotropic skin it barely moves (tested).
// No allocation after construction: the servos' targets are in arrays sized at construction.

#include <vector>

#include <ode/ode.h>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/robot_body.hpp"

namespace hk::plant {

inline constexpr double kSnakeJointRange_rad = 1.0;
inline constexpr double kSnakeServoGain_per_s = 20.0;
inline constexpr double kSnakeServoMaxSpeed_rad_s = 4.0;
inline constexpr double kSnakeServoMaxTorque_Nm = 2.5;
inline constexpr int kSnakeSegmentsMin = 3, kSnakeSegmentsMax = 21;

class SnakeRobot : public RobotBody {
 public:
  // Preconditions: kSnakeSegmentsMin <= segments <= kSnakeSegmentsMax, axes 1 or 2 (validated by
  // PlantConfig). The head at +x, the chain along x centred on (x, y), resting on ground_z.
  // isotropic_skin: the same friction in every direction (for the test of the mechanism).
  // max_torque_Nm: a servo's largest torque, > 0.
  SnakeRobot(OdeWorld& world, int segments, int axes, double x_m, double y_m, double ground_z_m,
             bool isotropic_skin = false, double max_torque_Nm = kSnakeServoMaxTorque_Nm);

  int motors() const override { return static_cast<int>(targets_.size()); }
  int sensors() const override { return motors(); }
  void command(const double* y) override;
  void before_step(double step_s) override;
  void sense(double* x) const override;
  // The middle segment's pose.
  Pose pose() const override;
  // Segment i's centre, world frame (for tests and figures).
  Pose segment_pose(int i) const { return pose_of(segments_[static_cast<std::size_t>(i)]); }
  int segments() const { return static_cast<int>(segments_.size()); }

 private:
  double angle(int k) const;
  void set_velocity(int k, double v);

  int axes_;
  std::vector<dBodyID> segments_;
  std::vector<dJointID> joints_;
  std::vector<double> targets_;  // rad, per joint axis
};

}  // namespace hk::plant
