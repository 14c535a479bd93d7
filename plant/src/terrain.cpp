// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/terrain.hpp"

#include <cmath>

#include "hk/plant/paraboloid_basin.hpp"

namespace hk::plant {
namespace {

const SurfaceMaterial kGround{0.8, 0.005, 0.0};

}  // namespace

double Terrain::height_m(Environment environment, double x_m, double y_m, double basin_curvature) {
  if (environment == Environment::kFlat) return 0.0;
  return Paraboloid{basin_curvature, kBasinRadius_m}.height_m(std::hypot(x_m, y_m));
}

Terrain::Terrain(OdeWorld& world, Environment environment, double basin_curvature)
    : environment_(environment) {
  if (environment == Environment::kFlat) {
    geom_ = dCreatePlane(world.space(), 0, 0, 1, 0);
  } else {
    geom_ = create_basin_geom(world.space(), Paraboloid{basin_curvature, kBasinRadius_m});
  }
  OdeWorld::set_material(geom_, kGround);
}

Terrain::~Terrain() { dGeomDestroy(geom_); }  // also leaves the world's space

}  // namespace hk::plant
