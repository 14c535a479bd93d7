// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/snake_robot.hpp"

#include <algorithm>

namespace hk::plant {
namespace {

constexpr double kLength_m = 0.2;  // along the chain
constexpr double kWidth_m = 0.08;
constexpr double kHeight_m = 0.05;
constexpr double kSpacing_m = 0.21;
constexpr double kMass_kg = 0.25;
constexpr double kStop_rad = 1.2;

// Along the segment (its body x) 0.1, across 1.0; soft contacts like the wheeled robot's.
const SurfaceMaterial kScales{0.1, 0.0, 0.0, 1e-3, 1.0};
const SurfaceMaterial kIsotropic{0.5, 0.0, 0.0, 1e-3};

}  // namespace

SnakeRobot::SnakeRobot(OdeWorld& world, int segments, int axes, double x_m, double y_m,
                       double ground_z_m, bool isotropic_skin, double max_torque_Nm)
    : axes_(axes) {
  const double z = ground_z_m + 0.5 * kHeight_m;
  const double head_x = x_m + 0.5 * (segments - 1) * kSpacing_m;
  // The middle segment is created last. Under motor noise alone the straight chain crept along
  // the order its bodies were created in, a numerical bias of ODE's quick-step (its exact
  // dWorldStep, 20 times slower, leaves none; the mechanism inside quick-step is not confirmed):
  // created head to tail, 0.24 m head first in 5 min; tail to head, as far tail first. Created
  // middle last, 0.015 to 0.028 m in 5 min (tested), still head first: smaller, not gone.
  segments_.resize(static_cast<std::size_t>(segments));
  const int middle = segments / 2;
  for (int n = 0; n < segments; ++n) {
    const int i = n < middle ? n : (n + 1 < segments ? n + 1 : middle);
    const dBodyID body = dBodyCreate(world.world());
    dMass mass;
    dMassSetBoxTotal(&mass, kMass_kg, kLength_m, kWidth_m, kHeight_m);
    dBodySetMass(body, &mass);
    dBodySetPosition(body, head_x - i * kSpacing_m, y_m, z);
    const dGeomID geom = dCreateBox(world.space(), kLength_m, kWidth_m, kHeight_m);
    dGeomSetBody(geom, body);
    OdeWorld::set_material(geom, isotropic_skin ? kIsotropic : kScales);
    segments_[static_cast<std::size_t>(i)] = body;
  }
  for (int j = 0; j + 1 < segments; ++j) {
    const double joint_x = head_x - (j + 0.5) * kSpacing_m;
    dJointID joint;
    if (axes == 1) {
      joint = dJointCreateHinge(world.world(), nullptr);
      dJointAttach(joint, segments_[j], segments_[j + 1]);
      dJointSetHingeAnchor(joint, joint_x, y_m, z);
      dJointSetHingeAxis(joint, 0, 0, 1);
      dJointSetHingeParam(joint, dParamLoStop, -kStop_rad);
      dJointSetHingeParam(joint, dParamHiStop, kStop_rad);
      dJointSetHingeParam(joint, dParamFMax, max_torque_Nm);
    } else {
      joint = dJointCreateUniversal(world.world(), nullptr);
      dJointAttach(joint, segments_[j], segments_[j + 1]);
      dJointSetUniversalAnchor(joint, joint_x, y_m, z);
      dJointSetUniversalAxis1(joint, 0, 0, 1);
      dJointSetUniversalAxis2(joint, 0, 1, 0);
      for (int p : {dParamLoStop, dParamLoStop2}) dJointSetUniversalParam(joint, p, -kStop_rad);
      for (int p : {dParamHiStop, dParamHiStop2}) dJointSetUniversalParam(joint, p, kStop_rad);
      for (int p : {dParamFMax, dParamFMax2}) {
        dJointSetUniversalParam(joint, p, max_torque_Nm);
      }
    }
    joints_.push_back(joint);
  }
  targets_.assign(static_cast<std::size_t>((segments - 1) * axes), 0.0);
}

double SnakeRobot::angle(int k) const {
  const dJointID joint = joints_[static_cast<std::size_t>(k / axes_)];
  if (axes_ == 1) return dJointGetHingeAngle(joint);
  return k % 2 == 0 ? dJointGetUniversalAngle1(joint) : dJointGetUniversalAngle2(joint);
}

void SnakeRobot::set_velocity(int k, double v) {
  const dJointID joint = joints_[static_cast<std::size_t>(k / axes_)];
  if (axes_ == 1) {
    dJointSetHingeParam(joint, dParamVel, v);
  } else {
    dJointSetUniversalParam(joint, k % 2 == 0 ? dParamVel : dParamVel2, v);
  }
}

void SnakeRobot::command(const double* y) {
  for (std::size_t k = 0; k < targets_.size(); ++k) targets_[k] = y[k] * kSnakeJointRange_rad;
}

void SnakeRobot::before_step(double) {
  for (int k = 0; k < motors(); ++k) {
    const double v = kSnakeServoGain_per_s * (targets_[static_cast<std::size_t>(k)] - angle(k));
    set_velocity(k, std::clamp(v, -kSnakeServoMaxSpeed_rad_s, kSnakeServoMaxSpeed_rad_s));
  }
}

void SnakeRobot::sense(double* x) const {
  for (int k = 0; k < sensors(); ++k) x[k] = angle(k) / kSnakeJointRange_rad;
}

Pose SnakeRobot::pose() const { return pose_of(segments_[segments_.size() / 2]); }

}  // namespace hk::plant
