// SPDX-License-Identifier: Apache-2.0
#pragma once
// The basin as exact geometry: the surface z = f(r) with f(r) = k r^2 for r <= R and k R^2
// beyond (a paraboloid bowl with a flat rim plateau), r = sqrt(x^2 + y^2). ODE gets it as a
// custom geom class with its own colliders, so contacts are computed on the smooth surface,
// without sampling and without allocating:
//   sphere:  the closest surface point to the centre (Newton's method on the radial cubic
//            2 k^2 s^3 + (1 - 2 k z) s - rho = 0, compared with the rim and the plateau)
//   capsule: three spheres along its axis (ends and middle)
//   ray:     the first root of the ray's quadratic in the bowl, or its hit on the plateau
// Valid for centres below the centre of curvature at the bottom, 1 / (2 k) (10 m for k = 0.05), far
// above the rim.

#include <ode/ode.h>

namespace hk::plant {

struct Paraboloid {
  double k;         // curvature, 1/m
  double radius_m;  // R, where the bowl meets the plateau

  double height_m(double r_m) const;

  // The surface point closest to (x, y, z): writes it to `surface` and returns the distance,
  // negative when (x, y, z) lies below the surface.
  double closest_point(const double p[3], double surface[3]) const;

  // Distance along the unit direction d from p to the first surface hit, or a negative value
  // when there is none within max_m.
  double ray_hit(const double p[3], const double d[3], double max_m) const;
};

// Creates the basin geom in `space` (ODE must be initialised). The geom is not placeable: the
// bowl's bottom is the world origin.
dGeomID create_basin_geom(dSpaceID space, const Paraboloid& shape);

}  // namespace hk::plant
