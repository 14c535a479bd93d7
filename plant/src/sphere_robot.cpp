// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/sphere_robot.hpp"

#include <algorithm>
#include <stdexcept>

namespace hk::plant {
namespace {

constexpr double kShellMass_kg = 0.3;
constexpr double kMass_kg = 1.0;
constexpr double kMassRadius_m = kSphereDiameter_m / 14;
constexpr double kStop = 1.1;  // slider stops at +-1.1 x range
constexpr double kIrRange_m = 1.5 * kSphereDiameter_m;

const SurfaceMaterial kShellSurface{2.0, 0.005, 0.005};

}  // namespace

SphereRobot::SphereRobot(OdeWorld& world, const std::array<double, 3>& centre_m, SensorSet sensors,
                         dGeomID terrain, double shell_damping_Nms)
    : shell_damping_Nms_(shell_damping_Nms),
      sensors_(sensors),
      ir_(kSphereDiameter_m / 2, kIrRange_m, terrain) {
  if (sensors == SensorSet::kWheelVelocity) {
    throw std::invalid_argument("the sphere has no wheel-velocity sensors");
  }
  const double r = kSphereDiameter_m / 2;
  shell_ = dBodyCreate(world.world());
  dMass shell_mass;
  // A thin shell: I = 2/3 m r^2 about every axis.
  const double inertia = 2.0 / 3.0 * kShellMass_kg * r * r;
  dMassSetParameters(&shell_mass, kShellMass_kg, 0, 0, 0, inertia, inertia, inertia, 0, 0, 0);
  dBodySetMass(shell_, &shell_mass);
  dBodySetPosition(shell_, centre_m[0], centre_m[1], centre_m[2]);
  const dGeomID shell_geom = dCreateSphere(world.space(), r);
  dGeomSetBody(shell_geom, shell_);
  OdeWorld::set_material(shell_geom, kShellSurface);

  for (int i = 0; i < 3; ++i) {
    masses_[i] = dBodyCreate(world.world());
    dMass m;
    dMassSetSphereTotal(&m, kMass_kg, kMassRadius_m);
    dBodySetMass(masses_[i], &m);
    dBodySetPosition(masses_[i], centre_m[0], centre_m[1], centre_m[2]);
    sliders_[i] = dJointCreateSlider(world.world(), nullptr);
    // Attached mass first: the slider position is then the mass's displacement along +axis.
    dJointAttach(sliders_[i], masses_[i], shell_);
    dJointSetSliderAxis(sliders_[i], i == 0 ? 1 : 0, i == 1 ? 1 : 0, i == 2 ? 1 : 0);
    dJointSetSliderParam(sliders_[i], dParamLoStop, -kStop * kSliderRange_m);
    dJointSetSliderParam(sliders_[i], dParamHiStop, kStop * kSliderRange_m);
  }
}

void SphereRobot::command(const double* y) {
  for (int i = 0; i < 3; ++i) target_m_[i] = y[i] * kSliderRange_m;
}

void SphereRobot::before_step(double) {
  for (int i = 0; i < 3; ++i) {
    const double e = target_m_[i] - dJointGetSliderPosition(sliders_[i]);
    const double v = dJointGetSliderPositionRate(sliders_[i]);
    integral_[i] += servo_.leak * (2.0 * e - integral_[i]);
    const double force = servo_.kp * (e + integral_[i]) - servo_.kd * v;
    dJointAddSliderForce(sliders_[i], std::clamp(force, -servo_.max_force, servo_.max_force));
  }
  const dReal* w = dBodyGetAngularVel(shell_);
  dBodyAddTorque(shell_, -shell_damping_Nms_ * w[0], -shell_damping_Nms_ * w[1],
                 -shell_damping_Nms_ * w[2]);
}

void SphereRobot::sense(double* x) const {
  // R is row-major 3 x 4: column j is body axis j in world coordinates, row 2 their z components.
  const dReal* R = dBodyGetRotation(shell_);
  switch (sensors_) {
    case SensorSet::kInfrared:
      ir_.read(shell_, x);
      return;
    case SensorSet::kVertical:
      x[0] = R[8];
      x[1] = R[9];
      x[2] = R[10];
      return;
    case SensorSet::kAxis:
    case SensorSet::kWheelVelocity:
    case SensorSet::kJointAngles:
      break;
  }
  x[0] = R[2];
  x[1] = R[6];
  x[2] = R[10];
}

Pose SphereRobot::pose() const { return pose_of(shell_); }

double SphereRobot::slider_position_m(int i) const { return dJointGetSliderPosition(sliders_[i]); }

}  // namespace hk::plant
