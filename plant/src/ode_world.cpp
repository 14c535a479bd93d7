// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/ode_world.hpp"

#include <algorithm>
#include <cmath>

namespace hk::plant {
namespace {

constexpr int kMaxContactsPerPair = 8;

// ODE's global state, initialised once per process and closed at exit.
struct OdeLibrary {
  OdeLibrary() { dInitODE2(0); }
  ~OdeLibrary() { dCloseODE(); }
};

void ensure_ode_initialised() { static OdeLibrary library; }

// Friction along and across an anisotropic geom's body x axis (projected on the contact plane):
// mu along it, mu2 across.
void anisotropic(const SurfaceMaterial* ma, dGeomID a, const SurfaceMaterial* mb, dGeomID b,
                 dContact* contact) {
  const bool first = ma->mu_across > 0;
  if (!first && !(mb->mu_across > 0)) return;
  const SurfaceMaterial* skin = first ? ma : mb;
  const SurfaceMaterial* other = first ? mb : ma;
  const dBodyID body = dGeomGetBody(first ? a : b);
  if (body == nullptr) return;
  const dReal* R = dBodyGetRotation(body);  // row-major 3x4: column 0 is the body's x axis
  const dReal* n = contact->geom.normal;
  dReal d[3] = {R[0], R[4], R[8]};
  const dReal along_n = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
  for (int k = 0; k < 3; ++k) d[k] -= along_n * n[k];
  const dReal norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  if (norm < 1e-6) return;  // the axis along the normal: no direction in the plane
  for (int k = 0; k < 3; ++k) contact->fdir1[k] = d[k] / norm;
  contact->surface.mode |= dContactMu2 | dContactFDir1;
  contact->surface.mu = skin->mu * other->mu;
  contact->surface.mu2 = skin->mu_across * other->mu;
}

}  // namespace

OdeWorld::OdeWorld(double step_s) : step_s_(step_s) {
  ensure_ode_initialised();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -9.81);
  dWorldSetERP(world_, 0.9);
  dWorldSetCFM(world_, 1e-4);
  dWorldSetQuickStepNumIterations(world_, 20);
  dWorldSetAutoDisableFlag(world_, 0);
  space_ = dSimpleSpaceCreate(nullptr);  // a handful of geoms; the hash space allocates per step
  contacts_ = dJointGroupCreate(0);
}

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(contacts_);
  dSpaceDestroy(space_);  // destroys the geoms in it
  dWorldDestroy(world_);  // destroys the bodies and joints
}

void OdeWorld::set_material(dGeomID geom, const SurfaceMaterial& material) {
  dGeomSetData(geom, const_cast<SurfaceMaterial*>(&material));
}

void OdeWorld::near_callback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<OdeWorld*>(data);
  const auto* ma = static_cast<const SurfaceMaterial*>(dGeomGetData(a));
  const auto* mb = static_cast<const SurfaceMaterial*>(dGeomGetData(b));
  if (ma == nullptr || mb == nullptr) return;
  const dBodyID ba = dGeomGetBody(a);
  const dBodyID bb = dGeomGetBody(b);
  if (ba != nullptr && bb != nullptr && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
  dContact contact[kMaxContactsPerPair];
  const int n = dCollide(a, b, kMaxContactsPerPair, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    dSurfaceParameters& s = contact[i].surface;
    s.mode = dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
    s.mu = ma->mu * mb->mu;
    s.slip1 = s.slip2 = ma->slip + mb->slip;
    s.soft_erp = 0.9;
    s.soft_cfm = std::max(ma->soft_cfm, mb->soft_cfm);
    anisotropic(ma, a, mb, b, &contact[i]);
    const double rolling = std::max(ma->rolling, mb->rolling);
    if (rolling > 0.0) {
      s.mode |= dContactRolling;
      s.rho = s.rho2 = rolling;
      s.rhoN = 0.0;
    }
    const dJointID joint = dJointCreateContact(self->world_, self->contacts_, &contact[i]);
    dJointAttach(joint, ba, bb);
  }
}

void OdeWorld::step() {
  // ODE's quick-step reorders constraints with its one process-wide random generator: each world
  // keeps its own generator state so that worlds never perturb each other.
  dRandSetSeed(random_state_);
  dSpaceCollide(space_, this, &OdeWorld::near_callback);
  dWorldQuickStep(world_, step_s_);
  random_state_ = dRandGetSeed();
  dJointGroupEmpty(contacts_);
  time_s_ += step_s_;
}

}  // namespace hk::plant
