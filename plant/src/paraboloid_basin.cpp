// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/paraboloid_basin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hk::plant {

double Paraboloid::height_m(double r_m) const {
  const double r = std::min(std::abs(r_m), radius_m);
  return k * r * r;
}

double Paraboloid::closest_point(const double p[3], double surface[3]) const {
  const double rho = std::hypot(p[0], p[1]);
  const double z = p[2];
  // Radial unit vector (any direction on the axis).
  const double ux = rho > 1e-12 ? p[0] / rho : 1.0;
  const double uy = rho > 1e-12 ? p[1] / rho : 0.0;

  // Bowl: minimise (s - rho)^2 + (k s^2 - z)^2 over 0 <= s <= R. Newton from s = min(rho, R).
  double s = std::min(rho, radius_m);
  for (int i = 0; i < 30; ++i) {
    const double g = 2 * k * k * s * s * s + (1 - 2 * k * z) * s - rho;
    const double dg = 6 * k * k * s * s + (1 - 2 * k * z);
    if (dg <= 0) break;
    const double next = std::clamp(s - g / dg, 0.0, radius_m);
    if (std::abs(next - s) < 1e-13) {
      s = next;
      break;
    }
    s = next;
  }
  double best_s = s;
  double best_z = k * s * s;
  double best = std::hypot(s - rho, best_z - z);
  // Plateau: beyond R the surface is the plane z = k R^2.
  const double rim_z = k * radius_m * radius_m;
  if (rho >= radius_m && std::abs(z - rim_z) < best) {
    best_s = rho;
    best_z = rim_z;
    best = std::abs(z - rim_z);
  }
  surface[0] = best_s * ux;
  surface[1] = best_s * uy;
  surface[2] = best_z;
  return z >= height_m(rho) ? best : -best;
}

double Paraboloid::ray_hit(const double p[3], const double d[3], double max_m) const {
  double best = std::numeric_limits<double>::infinity();
  // Bowl: k |p_xy + t d_xy|^2 = p_z + t d_z, i.e. a t^2 + b t + c = 0, hit with radius <= R.
  const double a = k * (d[0] * d[0] + d[1] * d[1]);
  const double b = 2 * k * (p[0] * d[0] + p[1] * d[1]) - d[2];
  const double c = k * (p[0] * p[0] + p[1] * p[1]) - p[2];
  const auto consider_bowl = [&](double t) {
    if (t < 0 || t > max_m || t >= best) return;
    if (std::hypot(p[0] + t * d[0], p[1] + t * d[1]) <= radius_m) best = t;
  };
  if (c >= 0 && std::hypot(p[0], p[1]) <= radius_m) {
    best = 0;  // starts on or below the bowl surface
  } else if (std::abs(a) < 1e-15) {
    if (std::abs(b) > 1e-15) consider_bowl(-c / b);
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double root = std::sqrt(disc);
      // Numerically stable pair of roots.
      const double q = -0.5 * (b + std::copysign(root, b));
      consider_bowl(q / a);
      if (q != 0) consider_bowl(c / q);
    }
  }
  // Plateau z = k R^2 at radius >= R.
  const double rim_z = k * radius_m * radius_m;
  if (std::abs(d[2]) > 1e-15) {
    const double t = (rim_z - p[2]) / d[2];
    if (t >= 0 && t <= max_m && t < best &&
        std::hypot(p[0] + t * d[0], p[1] + t * d[1]) >= radius_m) {
      best = t;
    }
  }
  return best <= max_m ? best : -1.0;
}

namespace {

constexpr int kCapsuleSpheres = 3;

// One contact for a sphere of radius r at centre c, if it touches the surface.
const Paraboloid& shape_of(dGeomID basin) {
  return *static_cast<const Paraboloid*>(dGeomGetClassData(basin));
}

int sphere_contact(dGeomID basin, dGeomID other, const double c[3], double r,
                   dContactGeom* contact) {
  double surface[3];
  const double distance = shape_of(basin).closest_point(c, surface);
  if (distance >= r) return 0;
  double n[3] = {c[0] - surface[0], c[1] - surface[1], c[2] - surface[2]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 1e-12) {
    const double sign = distance >= 0 ? 1.0 : -1.0;  // centre below the surface: push it up
    for (double& v : n) v *= sign / len;
  } else {
    n[0] = n[1] = 0;
    n[2] = 1;
  }
  for (int i = 0; i < 3; ++i) {
    contact->pos[i] = surface[i];
    contact->normal[i] = -n[i];  // ODE: the direction in which the first geom (the basin) leaves
  }
  contact->depth = r - distance;
  contact->g1 = basin;
  contact->g2 = other;
  contact->side1 = contact->side2 = -1;
  return 1;
}

int collide_sphere(dGeomID basin, dGeomID sphere, int flags, dContactGeom* contact, int) {
  if ((flags & 0xffff) < 1) return 0;
  const dReal* c = dGeomGetPosition(sphere);
  const double centre[3] = {c[0], c[1], c[2]};
  return sphere_contact(basin, sphere, centre, dGeomSphereGetRadius(sphere), contact);
}

int collide_capsule(dGeomID basin, dGeomID capsule, int flags, dContactGeom* contacts, int skip) {
  const int max_contacts = flags & 0xffff;
  dReal radius, length;
  dGeomCapsuleGetParams(capsule, &radius, &length);
  const dReal* c = dGeomGetPosition(capsule);
  const dReal* R = dGeomGetRotation(capsule);  // the axis is the local z: column 2
  int count = 0;
  for (int i = 0; i < kCapsuleSpheres && count < max_contacts; ++i) {
    const double along = (i - 1) * length / 2;
    const double centre[3] = {c[0] + along * R[2], c[1] + along * R[6], c[2] + along * R[10]};
    auto* slot = reinterpret_cast<dContactGeom*>(reinterpret_cast<char*>(contacts) + count * skip);
    count += sphere_contact(basin, capsule, centre, radius, slot);
  }
  return count;
}

int collide_ray(dGeomID basin, dGeomID ray, int flags, dContactGeom* contact, int) {
  if ((flags & 0xffff) < 1) return 0;
  dVector3 start, dir;
  dGeomRayGet(ray, start, dir);
  const double p[3] = {start[0], start[1], start[2]};
  const double d[3] = {dir[0], dir[1], dir[2]};
  const double t = shape_of(basin).ray_hit(p, d, dGeomRayGetLength(ray));
  if (t < 0) return 0;
  for (int i = 0; i < 3; ++i) contact->pos[i] = p[i] + t * d[i];
  contact->normal[0] = contact->normal[1] = 0;
  contact->normal[2] = 1;
  contact->depth = t;  // for rays: the distance from the ray's start
  contact->g1 = basin;
  contact->g2 = ray;
  contact->side1 = contact->side2 = -1;
  return 1;
}

dColliderFn* collider_for(int geom_class) {
  if (geom_class == dSphereClass) return &collide_sphere;
  if (geom_class == dCapsuleClass) return &collide_capsule;
  if (geom_class == dRayClass) return &collide_ray;
  return nullptr;
}

void infinite_aabb(dGeomID, dReal aabb[6]) {
  for (int i = 0; i < 6; i += 2) {
    aabb[i] = -dInfinity;
    aabb[i + 1] = dInfinity;
  }
}

int basin_class() {
  static const int id = [] {
    dGeomClass c{};
    c.bytes = sizeof(Paraboloid);  // each basin geom carries its shape
    c.collider = &collider_for;
    c.aabb = &infinite_aabb;
    c.aabb_test = nullptr;
    c.dtor = nullptr;
    return dCreateGeomClass(&c);
  }();
  return id;
}

}  // namespace

dGeomID create_basin_geom(dSpaceID space, const Paraboloid& shape) {
  const dGeomID geom = dCreateGeom(basin_class());
  *static_cast<Paraboloid*>(dGeomGetClassData(geom)) = shape;
  dSpaceAdd(space, geom);
  return geom;
}

}  // namespace hk::plant
