// SPDX-License-Identifier: Apache-2.0
#pragma once
// The ground the robots live on.
//   flat:  the plane z = 0.
//   basin: a circular paraboloid bowl z = k r^2 for r <= kBasinRadius_m (k = kBasinCurvature
//          unless the plant's config sets basin_curvature)
//          (r = sqrt(x^2 + y^2), k = 0.05 / m, rim height 1.25 m at r = 5 m; the wall slope is
//          2 k r, 0.2 at r = 2 m), flat at the rim height beyond, as exact geometry
//          (paraboloid_basin.hpp). A circulation at radius r needs v = r sqrt(2 g k), 1 m/s at
//          r = 1 m (an orbit every 6.3 s at any radius); the steeper k = 0.15 first tried kept the
//          damped sphere (sphere_robot.hpp) at the bottom.
// Ground material: friction 0.8, slip 0.005.

#include <ode/ode.h>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant_config.hpp"

namespace hk::plant {

inline constexpr double kBasinCurvature = 0.05;  // 1/m
inline constexpr double kBasinRadius_m = 5.0;

class Terrain {
 public:
  Terrain(OdeWorld& world, Environment environment, double basin_curvature = kBasinCurvature);
  ~Terrain();
  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;

  dGeomID geom() const { return geom_; }
  Environment environment() const { return environment_; }

  // Height of the ground surface at (x, y), in metres (the analytic shape, not the samples).
  static double height_m(Environment environment, double x_m, double y_m,
                         double basin_curvature = kBasinCurvature);

 private:
  Environment environment_;
  dGeomID geom_ = nullptr;
};

}  // namespace hk::plant
