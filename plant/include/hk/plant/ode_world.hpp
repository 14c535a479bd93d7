// SPDX-License-Identifier: Apache-2.0
#pragma once
// An ODE world with its collision space and contact joints, stepped at a fixed physics step.
// Gravity -9.81 m/s^2 along z; world ERP 0.9, CFM 1e-4; quick-step with 20 iterations.
//
// Contacts: every geom in the space may carry a SurfaceMaterial (geom data). A contact between
// two geoms gets friction mu = mu_1 * mu_2 (pyramid approximation; anisotropic where a material
// says so: along and across the geom's body x axis), slip = slip_1 + slip_2 (force-
// dependent slip), rolling friction max(rolling_1, rolling_2), soft ERP 0.9 and soft CFM
// max(soft_cfm_1, soft_cfm_2).
// Geoms of bodies joined by a joint do not collide. Geoms without a material do not collide.
// Deterministic: the same sequence of inputs gives bit-identical states, also with several worlds
// in one process (each keeps its own state of ODE's internal random generator).

#include <ode/ode.h>

namespace hk::plant {

struct SurfaceMaterial {
  double mu;       // Coulomb friction coefficient (combined by product)
  double slip;     // force-dependent slip (combined by sum)
  double rolling;  // rolling friction coefficient rho (combined by max); 0 = none
  // Contact softness (constraint force mixing, combined by max). The authors' wheeled robot has
  // soft contacts (0.1): with stiff ones (1e-4) it turned unstable above about 0.8 of its top
  // speed, started to spin about the vertical with both wheels driving forward, and kept spinning.
  double soft_cfm = 1e-4;
  // > 0: anisotropic, like a snake's scales: mu along the geom's body x axis, mu_across across
  // it (each times the other geom's mu; when both are anisotropic, the first one's directions).
  double mu_across = 0;
};

class OdeWorld {
 public:
  // Precondition: step_s > 0 (validated by PlantConfig).
  explicit OdeWorld(double step_s);
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  dWorldID world() const { return world_; }
  dSpaceID space() const { return space_; }
  // The material outlives the geom (the materials are static constants).
  static void set_material(dGeomID geom, const SurfaceMaterial& material);

  // Collision detection, one quick-step of step_s, contact joints cleared.
  void step();

  double step_s() const { return step_s_; }
  double time_s() const { return time_s_; }

 private:
  static void near_callback(void* data, dGeomID a, dGeomID b);

  dWorldID world_;
  dSpaceID space_;
  dJointGroupID contacts_;
  double step_s_;
  double time_s_ = 0.0;
  unsigned long random_state_ = 0;  // ODE's constraint-reordering generator, per world
};

}  // namespace hk::plant
