// SPDX-License-Identifier: Apache-2.0
#pragma once
// A robot in 3D for Foxglove's 3D panel: one foxglove.SceneUpdate (JSON encoding, with its JSON
// schema) per pose, in frame "world" (metres). The wire contract carries no robot kind, so the
// body is told by its motor count:
//   m = 3: the sphere (sphere_robot.hpp): the shell (diameter 1 m, translucent) and its three
//          masses, each drawn at its slider's target y_i * 0.25 m along body axis i (the servo
//          holds it there within about a centimetre; the true slider position is not on the wire);
//   m = 2: the two-wheeled robot (wheeled_robot.hpp): the capsule body as a box 1.0 x 0.5 x 0.5 m
//          along body x, and its wheels (radius 0.25 m) at body y = +-0.35 m;
//   else:  a marker sphere of 0.2 m at the pose.

#include <cstdint>
#include <string>

namespace hk::dashboard {

struct ScenePose {
  std::uint64_t stamp_ns = 0;            // the entity's time
  double position[3] = {0, 0, 0};        // world, m
  double orientation[4] = {1, 0, 0, 0};  // w, x, y, z: body to world
  const double* motors = nullptr;        // y, m values in [-1, 1] (nullptr: all 0)
  int motor_count = 0;
};

// The SceneUpdate (a JSON text) of robot `robot` at `pose`.
std::string scene_update_json(const std::string& robot, const ScenePose& pose);

// The JSON schema of the messages scene_update_json makes (schema name foxglove.SceneUpdate).
const std::string& scene_update_schema();

}  // namespace hk::dashboard
