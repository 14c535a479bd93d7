// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/foxglove_scene.hpp"

#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

namespace hk::dashboard {
namespace {

using nlohmann::json;
using Quaternion = std::array<double, 4>;  // w, x, y, z
using Vector = std::array<double, 3>;

constexpr double kSliderRange_m = 0.25;  // sphere_robot.hpp: y_i * 0.25 m

Quaternion multiply(const Quaternion& a, const Quaternion& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

// v rotated by the unit quaternion q.
Vector rotate(const Quaternion& q, const Vector& v) {
  const Quaternion p = multiply(multiply(q, {0, v[0], v[1], v[2]}), {q[0], -q[1], -q[2], -q[3]});
  return {p[1], p[2], p[3]};
}

json pose_json(const Vector& p, const Quaternion& q) {
  return {{"position", {{"x", p[0]}, {"y", p[1]}, {"z", p[2]}}},
          {"orientation", {{"x", q[1]}, {"y", q[2]}, {"z", q[3]}, {"w", q[0]}}}};
}

json color(double r, double g, double b, double a) {
  return {{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}

json primitive(const Vector& p, const Quaternion& q, const Vector& size, const json& colour) {
  return {{"pose", pose_json(p, q)},
          {"size", {{"x", size[0]}, {"y", size[1]}, {"z", size[2]}}},
          {"color", colour}};
}

Vector offset(const Vector& origin, const Quaternion& q, const Vector& body) {
  const Vector w = rotate(q, body);
  return {origin[0] + w[0], origin[1] + w[1], origin[2] + w[2]};
}

Quaternion normalised(const double* q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0) || !std::isfinite(norm)) return {1, 0, 0, 0};
  return {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
}

double motor(const ScenePose& pose, int i) {
  if (pose.motors == nullptr || i >= pose.motor_count || !std::isfinite(pose.motors[i])) return 0;
  return std::fmax(-1.0, std::fmin(1.0, pose.motors[i]));
}

json vector_schema(std::initializer_list<const char*> keys) {
  json properties = json::object();
  for (const char* k : keys) properties[k] = {{"type", "number"}};
  return {{"type", "object"}, {"properties", properties}};
}

}  // namespace

std::string scene_update_json(const std::string& robot, const ScenePose& pose) {
  const Vector origin = {pose.position[0], pose.position[1], pose.position[2]};
  const Quaternion q = normalised(pose.orientation);
  json spheres = json::array(), cubes = json::array(), cylinders = json::array();
  if (pose.motor_count == 3) {
    spheres.push_back(primitive(origin, q, {1, 1, 1}, color(0.3, 0.5, 0.9, 0.25)));
    const json colours[3] = {color(0.9, 0.2, 0.2, 1), color(0.2, 0.8, 0.2, 1),
                             color(0.2, 0.3, 0.95, 1)};
    for (int i = 0; i < 3; ++i) {
      Vector along = {0, 0, 0};
      along[i] = motor(pose, i) * kSliderRange_m;
      spheres.push_back(primitive(offset(origin, q, along), q, {0.12, 0.12, 0.12}, colours[i]));
    }
  } else if (pose.motor_count == 2) {
    cubes.push_back(primitive(origin, q, {1.0, 0.5, 0.5}, color(0.85, 0.6, 0.2, 0.9)));
    const double half = std::sqrt(0.5);
    const Quaternion axle = multiply(q, {half, half, 0, 0});  // a cylinder's axis is its z
    for (const double side : {0.35, -0.35}) {
      cylinders.push_back(primitive(offset(origin, q, {0, side, 0}), axle, {0.5, 0.5, 0.1},
                                    color(0.2, 0.2, 0.2, 1)));
    }
  } else {
    spheres.push_back(primitive(origin, q, {0.2, 0.2, 0.2}, color(0.9, 0.9, 0.9, 1)));
  }
  for (json& c : cylinders) {
    c["bottom_scale"] = 1;
    c["top_scale"] = 1;
  }
  const json time = {{"sec", pose.stamp_ns / 1'000'000'000ull},
                     {"nsec", pose.stamp_ns % 1'000'000'000ull}};
  const json entity = {{"timestamp", time},
                       {"frame_id", "world"},
                       {"id", robot},
                       {"lifetime", {{"sec", 0}, {"nsec", 0}}},
                       {"frame_locked", false},
                       {"metadata", json::array()},
                       {"arrows", json::array()},
                       {"cubes", cubes},
                       {"spheres", spheres},
                       {"cylinders", cylinders},
                       {"lines", json::array()},
                       {"triangles", json::array()},
                       {"texts", json::array()},
                       {"models", json::array()}};
  return json{{"deletions", json::array()}, {"entities", json::array({entity})}}.dump();
}

const std::string& scene_update_schema() {
  static const std::string schema = [] {
    const json vec3 = vector_schema({"x", "y", "z"});
    const json pose = {
        {"type", "object"},
        {"properties", {{"position", vec3}, {"orientation", vector_schema({"x", "y", "z", "w"})}}}};
    const json shape = {{"type", "object"},
                        {"properties",
                         {{"pose", pose},
                          {"size", vec3},
                          {"color", vector_schema({"r", "g", "b", "a"})},
                          {"bottom_scale", {{"type", "number"}}},
                          {"top_scale", {{"type", "number"}}}}}};
    const json shapes = {{"type", "array"}, {"items", shape}};
    const json time = {{"type", "object"},
                       {"properties",
                        {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                         {"nsec", {{"type", "integer"}, {"minimum", 0}}}}}};
    json entity_properties = {{"timestamp", time},
                              {"frame_id", {{"type", "string"}}},
                              {"id", {{"type", "string"}}},
                              {"lifetime", time},
                              {"frame_locked", {{"type", "boolean"}}},
                              {"metadata", {{"type", "array"}}},
                              {"cubes", shapes},
                              {"spheres", shapes},
                              {"cylinders", shapes}};
    for (const char* other : {"arrows", "lines", "triangles", "texts", "models"}) {
      entity_properties[other] = {{"type", "array"}};
    }
    const json entity = {{"type", "object"}, {"properties", entity_properties}};
    return json{{"title", "foxglove.SceneUpdate"},
                {"type", "object"},
                {"properties",
                 {{"deletions", {{"type", "array"}}},
                  {"entities", {{"type", "array"}, {"items", entity}}}}}}
        .dump();
  }();
  return schema;
}

}  // namespace hk::dashboard
