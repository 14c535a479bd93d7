// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/foxglove_scene.hpp"

#include <cmath>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using hk::dashboard::scene_update_json;
using hk::dashboard::ScenePose;
using nlohmann::json;

namespace {
double at(const json& primitive, const char* axis) { return primitive["pose"]["position"][axis]; }
}  // namespace

TEST_CASE("TheSpheresMassesSitAtTheirSliderTargetsAlongTheRotatedBodyAxes",
          "[dashboard][foxglove]") {
  ScenePose p;
  p.position[0] = 2;
  p.position[2] = 0.5;
  // 90 degrees about world z: body x points along world y, body y along world -x.
  p.orientation[0] = std::sqrt(0.5);
  p.orientation[3] = std::sqrt(0.5);
  const double y[3] = {1.0, -0.5, 2.0};  // the last beyond the range: drawn at the slider's end
  p.motors = y;
  p.motor_count = 3;
  p.stamp_ns = 3'000'000'001ull;
  const json scene = json::parse(scene_update_json("S", p));
  const json& e = scene["entities"][0];
  CHECK(e["id"] == "S");
  CHECK(e["frame_id"] == "world");
  CHECK(e["timestamp"]["sec"] == 3);
  CHECK(e["timestamp"]["nsec"] == 1);
  REQUIRE(e["spheres"].size() == 4);
  CHECK(e["spheres"][0]["size"]["x"] == 1.0);  // the shell, 1 m
  CHECK(at(e["spheres"][1], "x") == Approx(2.0).margin(1e-12));
  CHECK(at(e["spheres"][1], "y") == Approx(0.25).margin(1e-12));
  CHECK(at(e["spheres"][2], "x") == Approx(2.125).margin(1e-12));
  CHECK(at(e["spheres"][2], "y") == Approx(0.0).margin(1e-12));
  CHECK(at(e["spheres"][3], "z") == Approx(0.75).margin(1e-12));
}

TEST_CASE("TheWheeledRobotHasABodyAndTwoWheelsOnItsAxle", "[dashboard][foxglove]") {
  ScenePose p;
  p.motor_count = 2;
  const json e = json::parse(scene_update_json("W", p))["entities"][0];
  REQUIRE(e["cubes"].size() == 1);
  REQUIRE(e["cylinders"].size() == 2);
  CHECK(at(e["cylinders"][0], "y") == Approx(0.35));
  CHECK(at(e["cylinders"][1], "y") == Approx(-0.35));
  // A wheel's axis (a cylinder's z) along the body y: rotated 90 degrees about x.
  CHECK(e["cylinders"][0]["pose"]["orientation"]["x"].get<double>() == Approx(std::sqrt(0.5)));
  CHECK(e["spheres"].empty());
}

TEST_CASE("ABadQuaternionOrMotorValueStillGivesAFiniteScene", "[dashboard][foxglove]") {
  ScenePose p;
  p.orientation[0] = 0;
  const double y[3] = {NAN, INFINITY, 0};
  p.motors = y;
  p.motor_count = 3;
  const std::string text = scene_update_json("S", p);
  CHECK(text.find("null") == std::string::npos);
  CHECK(json::parse(hk::dashboard::scene_update_schema())["title"] == "foxglove.SceneUpdate");
}
