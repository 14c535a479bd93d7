#include "hk/plant/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace hk::plant {
namespace {

const SurfaceMaterial kGround{0.8, 0.005, 0.0};
constexpr double kHalfPi = 1.5707963267948966;

}  // namespace

double Terrain::height_m(Environment environment, double x_m, double y_m) {
  if (environment == Environment::kFlat) return 0.0;
  const double r = std::min(std::hypot(x_m, y_m), kBasinRadius_m);
  return kBasinCurvature * r * r;
}

Terrain::Terrain(OdeWorld& world, Environment environment) : environment_(environment) {
  if (environment == Environment::kFlat) {
    geom_ = dCreatePlane(world.space(), 0, 0, 1, 0);
  } else {
    const int samples = static_cast<int>(std::lround(kBasinExtent_m / kBasinSpacing_m)) + 1;
    // ODE's heightfield lies in its local x-z plane with heights along local y; the geom is
    // turned +90 degrees about x so that local y is world z and local z is world -y.
    std::vector<double> heights(static_cast<std::size_t>(samples) * samples);
    for (int iz = 0; iz < samples; ++iz) {
      for (int ix = 0; ix < samples; ++ix) {
        const double x = -kBasinExtent_m / 2 + ix * kBasinSpacing_m;
        const double local_z = -kBasinExtent_m / 2 + iz * kBasinSpacing_m;
        heights[static_cast<std::size_t>(iz) * samples + ix] = height_m(environment, x, -local_z);
      }
    }
    heightfield_ = dGeomHeightfieldDataCreate();
    dGeomHeightfieldDataBuildDouble(heightfield_, heights.data(), 1, kBasinExtent_m, kBasinExtent_m,
                                    samples, samples, 1.0, 0.0, 1.0, 0);
    dGeomHeightfieldDataSetBounds(heightfield_, 0.0, height_m(environment, kBasinRadius_m, 0));
    geom_ = dCreateHeightfield(world.space(), heightfield_, 1);
    dMatrix3 R;
    dRFromAxisAndAngle(R, 1, 0, 0, kHalfPi);
    dGeomSetRotation(geom_, R);
  }
  OdeWorld::set_material(geom_, kGround);
}

Terrain::~Terrain() {
  dGeomDestroy(geom_);  // before its heightfield data; also leaves the world's space
  if (heightfield_ != nullptr) dGeomHeightfieldDataDestroy(heightfield_);
}

}  // namespace hk::plant
