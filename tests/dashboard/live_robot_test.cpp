// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/live_robot.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace {

using hk::dashboard::DaemonHealthView;
using hk::dashboard::LiveRobot;
using hk::dashboard::ModelSample;
using nlohmann::json;

}  // namespace

TEST_CASE("ALiveFrameHoldsEverySampleSinceTheLastFrameByChannel", "[dashboard]") {
  LiveRobot r("S", 3, 2, 16);
  CHECK_FALSE(r.has_news());
  for (int k = 0; k < 4; ++k) {
    const double x[3] = {0.1 * k, 1.0 + k, -k * 1.0};
    const double y[2] = {0.5, -0.25 * k};
    r.sensors(100 + k, 2.0 + 0.02 * k, x);
    r.motors(100 + k, y);
  }
  CHECK(r.has_news());
  const json f = json::parse(r.frame_json());
  CHECK(f["type"] == "robot");
  CHECK(f["robot"] == "S");
  CHECK(f["n"] == 3);
  CHECK(f["m"] == 2);
  CHECK(f["sensors"]["seq"] == json({100, 101, 102, 103}));
  CHECK(f["sensors"]["t"][3].get<double>() == Approx(2.06));
  CHECK(f["sensors"]["x"][1] == json({1.0, 2.0, 3.0, 4.0}));
  CHECK(f["motors"]["y"][1][2].get<double>() == Approx(-0.5));
  CHECK(f["dropped"]["sensors"] == 0);
  // The next frame starts empty.
  CHECK_FALSE(r.has_news());
  const json next = json::parse(r.frame_json());
  CHECK(next["sensors"]["seq"].empty());
  CHECK(next["sensors"]["x"][0].empty());
}

TEST_CASE("ALiveFrameCarriesDetATheSingularValuesEAndTheNewestAAndC", "[dashboard]") {
  LiveRobot r("W", 2, 2, 8);
  const double A[4] = {1, 2, 3, 4}, C[4] = {-1, 0, 0, -1};
  ModelSample s;
  s.step = 41;
  s.t = 0.82;
  s.det_A = -2;
  s.sigma_min = 0.37;
  s.sigma_max = 5.46;
  s.E = 0.125;
  s.xi_norm = 0.5;
  s.A = A;
  s.C = C;
  s.learn_controller = true;
  r.model(s);
  const json f = json::parse(r.frame_json());
  CHECK(f["model"]["step"] == json({41}));
  CHECK(f["model"]["det_A"][0].get<double>() == -2.0);
  CHECK(f["model"]["sigma_max"][0].get<double>() == 5.46);
  CHECK(f["model"]["E"][0].get<double>() == 0.125);
  CHECK(f["matrices"]["A"] == json({1.0, 2.0, 3.0, 4.0}));
  CHECK(f["matrices"]["C"] == json({-1.0, 0.0, 0.0, -1.0}));
  CHECK(f["learning"]["controller"] == true);
  CHECK(f["learning"]["model"] == false);
  // The matrices stay in every later frame (a page that connects late still shows them).
  CHECK(json::parse(r.frame_json())["matrices"]["A"][3] == 4.0);
}

TEST_CASE("AFrameHasABoundSamplesBeyondItAreCountedNotKept", "[dashboard]") {
  LiveRobot r("S", 1, 1, 5);
  const double x = 0.5;
  for (int k = 0; k < 12; ++k) r.sensors(k, k * 0.02, &x);
  const json f = json::parse(r.frame_json());
  CHECK(f["sensors"]["seq"].size() == 5);
  CHECK(f["dropped"]["sensors"] == 7);
  for (int k = 0; k < 3; ++k) r.sensors(20 + k, k * 0.02, &x);
  CHECK(json::parse(r.frame_json())["sensors"]["seq"].size() == 3);
  CHECK_THROWS_AS(LiveRobot("S", 0, 1, 5), std::invalid_argument);
  CHECK_THROWS_AS(LiveRobot("S", 1, 1, 0), std::invalid_argument);
}

TEST_CASE("TextFromTheWireIsEscapedAndBytesThatAreNotUtf8Replaced", "[dashboard]") {
  LiveRobot r("S", 1, 1, 4);
  DaemonHealthView h;
  h.rate_hz = 50;
  h.note = std::string("</script><img src=x onerror=alert(1)>\"\\ \xff\xfe\xc3(");
  r.health("plant", h);
  r.health("monitor", h);  // not the plant's or the controller's: not kept
  std::string text;
  REQUIRE_NOTHROW(text = r.frame_json());
  const json f = json::parse(text);
  CHECK(f["health"].size() == 1);
  const std::string note = f["health"]["plant"]["note"];
  CHECK(note.find("<img src=x onerror=alert(1)>") != std::string::npos);  // as text, not markup
  CHECK(note.find("\xff") == std::string::npos);
}

TEST_CASE("ANaNInAFrameIsWrittenAsNullWhichThePageShowsAsAGap", "[dashboard]") {
  LiveRobot r("S", 1, 1, 4);
  ModelSample s;
  s.det_A = std::numeric_limits<double>::quiet_NaN();
  r.model(s);
  const json f = json::parse(r.frame_json());
  CHECK(f["model"]["det_A"][0].is_null());
}
