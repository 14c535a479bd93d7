// SPDX-License-Identifier: Apache-2.0
#pragma once
// The spherical robot of the paper's Experiments III and IV (after Julius Popp's sphere;
// dimensions from the authors' own simulator): a shell of diameter 1 m and 0.3 kg, with three
// point masses of 1 kg on sliders along the body x, y and z axes through the centre. The sliders
// stop at +-1.1 times the range; the masses do not collide with anything.
//   motors  y_i in [-1, 1]: target position of mass i along body axis i, y_i * 0.25 m
//           (0.25 diameter), held by a position servo per slider:
//             force = kp (e + I) - kd v,  I <- I + leak (2 e - I),  |force| <= max_force
//           e the position error (m), v the slider velocity (m/s); kp 200 N/m, kd 60 N s/m,
//           leak 0.05 per physics step, max_force 200 N
//   sensors axis:     the body z axis in world coordinates (3 values, a unit vector; Exp. III)
//           vertical: the projections of the body x, y and z axes on the world z axis (Exp. IV:
//                     "the projections of the z-axis of the body coordinate system on the z-axis
//                     of the world coordinates"), i.e. the world's vertical in body coordinates
//                     (3 values, a unit vector)
//           infrared: six distance sensors (see infrared_sensors.hpp), 6 values in [0, 1]
// The shell has friction 2 and slip 0.005, a small rolling friction (0.005) so that a released
// sphere comes to rest, and a rolling damping torque -c omega that bounds its speed (c = 0.3 N m s
// unless the plant's config sets shell_damping_Nms).

#include <array>

#include <ode/ode.h>

#include "hk/plant/infrared_sensors.hpp"
#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant_config.hpp"
#include "hk/plant/robot_body.hpp"

namespace hk::plant {

inline constexpr double kSphereDiameter_m = 1.0;
inline constexpr double kSliderRange_m = 0.25 * kSphereDiameter_m;
// Rolling losses of the shell (deformation, air) as a torque -c omega: without them the masses
// can drive the sphere ever faster (rolling friction alone does not grow with speed).
inline constexpr double kShellDamping_Nms = 0.3;

struct SliderServo {
  double kp = 200.0;
  double kd = 60.0;
  double leak = 0.05;
  double max_force = 200.0;
};

class SphereRobot : public RobotBody {
 public:
  // The shell's centre at `centre` (world, m), body axes along the world axes. `sensors` is
  // kAxis, kVertical or kInfrared (the six IR sensors are read against `terrain`).
  // Throws std::invalid_argument for kWheelVelocity.
  SphereRobot(OdeWorld& world, const std::array<double, 3>& centre_m, SensorSet sensors,
              dGeomID terrain, double shell_damping_Nms = kShellDamping_Nms);

  int motors() const override { return 3; }
  int sensors() const override { return sensors_ == SensorSet::kInfrared ? 6 : 3; }
  void command(const double* y) override;
  void before_step(double step_s) override;
  void sense(double* x) const override;
  Pose pose() const override;

  // Position of mass i along its slider, in metres (for tests).
  double slider_position_m(int i) const;
  dBodyID shell() const { return shell_; }

 private:
  dBodyID shell_;
  std::array<dBodyID, 3> masses_{};
  std::array<dJointID, 3> sliders_{};
  std::array<double, 3> target_m_{};
  std::array<double, 3> integral_{};
  SliderServo servo_;
  double shell_damping_Nms_;
  SensorSet sensors_;
  InfraredSensors ir_;
};

}  // namespace hk::plant
