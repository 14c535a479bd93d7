// SPDX-License-Identifier: Apache-2.0
#include "hk/plant/robot_body.hpp"

namespace hk::plant {

Pose pose_of(dBodyID body) {
  Pose p;
  const dReal* pos = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  const dReal* v = dBodyGetLinearVel(body);
  const dReal* w = dBodyGetAngularVel(body);
  for (int i = 0; i < 3; ++i) {
    p.position_m[i] = pos[i];
    p.linear_velocity_m_s[i] = v[i];
    p.angular_velocity_rad_s[i] = w[i];
  }
  for (int i = 0; i < 4; ++i) p.orientation[i] = q[i];
  return p;
}

}  // namespace hk::plant
