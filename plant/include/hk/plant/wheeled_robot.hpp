// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two-wheeled robot of the paper's Experiments I and II (dimensions from the authors' own
// simulator): a capsule body (radius 0.25 m, length 0.5 m, 4 kg) lying along x, and two spherical
// wheels (radius 0.25 m, 0.2 kg) at y = +-0.35 m on hinges along y, no steering.
//   motors  y_i in [-1, 1]: target wheel angular velocity y_i * 12 rad/s, motor force at most 8
//   sensors x_i = measured wheel angular velocity / 12 ("wheel counters"), i = 0 left (+y), 1 right
// Positive values drive forward (+x of the body). Equal values drive straight at about
// y * 12 rad/s * 0.25 m = 3 y m/s; opposite values turn on the spot.
// Friction: wheels 5, body 0.1 (times the ground's 0.8).

#include <ode/ode.h>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/robot_body.hpp"

namespace hk::plant {

inline constexpr double kWheelMaxSpeed_rad_s = 12.0;
inline constexpr double kWheelMaxForce = 8.0;
inline constexpr double kWheelRadius_m = 0.25;

class WheeledRobot : public RobotBody {
 public:
  // Places the robot with its wheels on the ground at (x, y, ground_z), facing +x.
  WheeledRobot(OdeWorld& world, double x_m, double y_m, double ground_z_m);

  int motors() const override { return 2; }
  int sensors() const override { return 2; }
  void command(const double* y) override;
  void before_step(double) override {}
  void sense(double* x) const override;
  Pose pose() const override;

 private:
  dBodyID body_;
  dBodyID wheels_[2];
  dJointID hinges_[2];
};

}  // namespace hk::plant
