#pragma once
// The ground the robots live on.
//   flat:  the plane z = 0.
//   basin: a circular paraboloid bowl z = kBasinCurvature * r^2 for r <= kBasinRadius_m
//          (r = sqrt(x^2 + y^2), rim height 1.35 m at r = 3 m; the wall slope is 2 k r, 0.45 at
//          r = 1.5 m), flat at the rim height beyond, as exact geometry (paraboloid_basin.hpp).
//          A sphere of diameter 1 m can circulate in it at constant height.
// Ground material: friction 0.8, slip 0.005.

#include <ode/ode.h>

#include "hk/plant/ode_world.hpp"
#include "hk/plant/plant_config.hpp"

namespace hk::plant {

inline constexpr double kBasinCurvature = 0.15;  // 1/m
inline constexpr double kBasinRadius_m = 3.0;

class Terrain {
 public:
  Terrain(OdeWorld& world, Environment environment);
  ~Terrain();
  Terrain(const Terrain&) = delete;
  Terrain& operator=(const Terrain&) = delete;

  dGeomID geom() const { return geom_; }
  Environment environment() const { return environment_; }

  // Height of the ground surface at (x, y), in metres (the analytic shape, not the samples).
  static double height_m(Environment environment, double x_m, double y_m);

 private:
  Environment environment_;
  dGeomID geom_ = nullptr;
};

}  // namespace hk::plant
