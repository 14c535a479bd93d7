// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/wheeled_robot.hpp"

namespace hk::plant {
namespace {

constexpr double kBodyRadius_m = 0.25;
constexpr double kBodyLength_m = 0.5;
constexpr double kBodyMass_kg = 4.0;
constexpr double kWheelMass_kg = 0.2;
constexpr double kWheelOffset_m = 0.35;
constexpr double kHalfPi = 1.5707963267948966;

const SurfaceMaterial kWheelSurface{5.0, 0.0, 0.0, 0.1};
const SurfaceMaterial kBodySurface{0.1, 0.0, 0.0, 0.1};

}  // namespace

WheeledRobot::WheeledRobot(OdeWorld& world, double x_m, double y_m, double ground_z_m) {
  const double z = ground_z_m + kWheelRadius_m;
  body_ = dBodyCreate(world.world());
  dMass mass;
  dMassSetCapsuleTotal(&mass, kBodyMass_kg, 3, kBodyRadius_m, kBodyLength_m);
  dMatrix3 along_x;
  dRFromAxisAndAngle(along_x, 0, 1, 0, kHalfPi);  // the capsule's axis (local z) along world x
  dMassRotate(&mass, along_x);
  dBodySetMass(body_, &mass);
  dBodySetPosition(body_, x_m, y_m, z);
  const dGeomID body_geom = dCreateCapsule(world.space(), kBodyRadius_m, kBodyLength_m);
  dGeomSetBody(body_geom, body_);
  dGeomSetOffsetRotation(body_geom, along_x);
  OdeWorld::set_material(body_geom, kBodySurface);

  for (int i = 0; i < 2; ++i) {
    const double side = i == 0 ? 1.0 : -1.0;  // wheel 0 on the left (+y)
    wheels_[i] = dBodyCreate(world.world());
    dMass wheel_mass;
    dMassSetSphereTotal(&wheel_mass, kWheelMass_kg, kWheelRadius_m);
    dBodySetMass(wheels_[i], &wheel_mass);
    dBodySetPosition(wheels_[i], x_m, y_m + side * kWheelOffset_m, z);
    const dGeomID wheel_geom = dCreateSphere(world.space(), kWheelRadius_m);
    dGeomSetBody(wheel_geom, wheels_[i]);
    OdeWorld::set_material(wheel_geom, kWheelSurface);

    hinges_[i] = dJointCreateHinge(world.world(), nullptr);
    dJointAttach(hinges_[i], body_, wheels_[i]);
    dJointSetHingeAnchor(hinges_[i], x_m, y_m + side * kWheelOffset_m, z);
    // The joint measures the body relative to the wheel: about -y, a positive rate is the
    // wheel turning about +y relative to the body, rolling it towards +x.
    dJointSetHingeAxis(hinges_[i], 0, -1, 0);
    dJointSetHingeParam(hinges_[i], dParamFMax, kWheelMaxForce);
    dJointSetHingeParam(hinges_[i], dParamVel, 0.0);
  }
}

void WheeledRobot::command(const double* y) {
  for (int i = 0; i < 2; ++i) {
    dJointSetHingeParam(hinges_[i], dParamVel, y[i] * kWheelMaxSpeed_rad_s);
  }
}

void WheeledRobot::sense(double* x) const {
  for (int i = 0; i < 2; ++i) x[i] = dJointGetHingeAngleRate(hinges_[i]) / kWheelMaxSpeed_rad_s;
}

Pose WheeledRobot::pose() const { return pose_of(body_); }

}  // namespace hk::plant
