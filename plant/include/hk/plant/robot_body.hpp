// SPDX-License-Identifier: Apache-2.0
#pragma once
// What every simulated robot offers the plant: motors in, sensors out, ground truth.

#include <array>

#include <ode/ode.h>

namespace hk::plant {

// Ground truth of the main body, world frame.
struct Pose {
  std::array<double, 3> position_m{};
  std::array<double, 4> orientation{1, 0, 0, 0};  // unit quaternion w, x, y, z (body to world)
  std::array<double, 3> linear_velocity_m_s{};
  std::array<double, 3> angular_velocity_rad_s{};
};

// Ground truth of any ODE body.
Pose pose_of(dBodyID body);

class RobotBody {
 public:
  virtual ~RobotBody() = default;
  virtual int motors() const = 0;
  virtual int sensors() const = 0;
  // Motor values in [-1, 1] (checked by the plant). Takes effect from the next physics step on.
  virtual void command(const double* y) = 0;
  // Called before every physics step (servo forces). No allocation.
  virtual void before_step(double step_s) = 0;
  // Writes sensors() values. No allocation.
  virtual void sense(double* x) const = 0;
  virtual Pose pose() const = 0;
};

}  // namespace hk::plant
