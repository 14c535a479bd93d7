// SPDX-License-Identifier: Apache-2.0
#pragma once
// Six infra-red distance sensors on a body: at the points where the body's +-x, +-y, +-z axes
// meet a sphere of radius `radius_m` around its centre, each looking outwards along its axis
// with range `range_m` (1.5 diameters for the sphere). Each value is
//   x = ((range - d) / range)^1.5  in [0, 1],  d the distance to the nearest surface hit,
// and 0 when nothing is within range (the paper's x = s^alpha, alpha = 1.5). Order: +x, -x, +y,
// -y, +z, -z. Only the given target geom (the terrain) is sensed.

#include <array>

#include <ode/ode.h>

namespace hk::plant {

class InfraredSensors {
 public:
  InfraredSensors(double radius_m, double range_m, dGeomID target);
  ~InfraredSensors();
  InfraredSensors(const InfraredSensors&) = delete;
  InfraredSensors& operator=(const InfraredSensors&) = delete;

  // Writes the six values for `body`'s current pose. No allocation.
  void read(dBodyID body, double* x) const;

  double range_m() const { return range_m_; }

 private:
  double radius_m_;
  double range_m_;
  dGeomID target_;
  dGeomID ray_;
};

}  // namespace hk::plant
