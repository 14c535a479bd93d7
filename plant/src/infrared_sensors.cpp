// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/infrared_sensors.hpp"

#include <cmath>

namespace hk::plant {

InfraredSensors::InfraredSensors(double radius_m, double range_m, dGeomID target)
    : radius_m_(radius_m), range_m_(range_m), target_(target) {
  ray_ = dCreateRay(nullptr, range_m);  // in no space: it never makes contact joints
}

InfraredSensors::~InfraredSensors() { dGeomDestroy(ray_); }

void InfraredSensors::read(dBodyID body, double* x) const {
  const dReal* centre = dBodyGetPosition(body);
  const dReal* R = dBodyGetRotation(body);  // row-major 3 x 4
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = 0; sign < 2; ++sign) {
      const double s = sign == 0 ? 1.0 : -1.0;
      // Body axis `axis` in world coordinates: column `axis` of R.
      const double d[3] = {s * R[axis], s * R[4 + axis], s * R[8 + axis]};
      dGeomRaySet(ray_, centre[0] + radius_m_ * d[0], centre[1] + radius_m_ * d[1],
                  centre[2] + radius_m_ * d[2], d[0], d[1], d[2]);
      dContactGeom hit;
      double value = 0.0;
      if (dCollide(ray_, target_, 1, &hit, sizeof(dContactGeom)) > 0 && hit.depth <= range_m_) {
        value = std::pow((range_m_ - hit.depth) / range_m_, 1.5);
      }
      x[2 * axis + sign] = value;
    }
  }
}

}  // namespace hk::plant
