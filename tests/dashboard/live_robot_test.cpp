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
    r.sensors(100 + k, 2.0 + 0.02 * k, x, 1000 + k);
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
  CHECK(f["sensors"]["stamp_first_ns"] == 1000);
  CHECK(f["sensors"]["stamp_last_ns"] == 1003);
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

TEST_CASE("BeyondItsBoundThePathIsThinnedAndStillSpansTheFramesStretch", "[dashboard]") {
  LiveRobot r("S", 1, 1, 4);
  for (int k = 0; k < 20; ++k) r.pose(k * 0.02, k, -k);
  const json f = json::parse(r.frame_json());
  const auto& x = f["path"]["x"];
  const auto& y = f["path"]["y"];
  REQUIRE(x.size() <= 4);
  CHECK(x.front() == 0.0);
  CHECK(x.back().get<double>() >= 16.0);  // the newest stretch is there, not cut at pose 4
  for (std::size_t i = 0; i < x.size(); ++i) {
    CHECK(y[i].get<double>() == -x[i].get<double>());  // x and y stay paired
    if (i > 0) CHECK(x[i].get<double>() > x[i - 1].get<double>());
  }
  CHECK(f["dropped"]["path"] == 20 - x.size());
  for (int k = 0; k < 3; ++k) r.pose(k * 0.02, k, 0);  // a new frame starts at full rate
  CHECK(json::parse(r.frame_json())["path"]["x"].size() == 3);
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

TEST_CASE("ALiveFrameCarriesTheNewSpectrumColumnsOfEveryChannel", "[dashboard]") {
  LiveRobot r("S", 2, 1, 4);
  const double sensors[2 * 3] = {1, 2, 3, 10, 20, 30};  // two channels of three bins
  r.spectrum(false, 4.5, sensors, 3, 0.5);
  const double motors[3] = {7, 8, 9};
  r.spectrum(true, 5.0, motors, 3, 0.5);
  r.spectrum(true, 5.5, motors, 3, 0.5);
  const json f = json::parse(r.frame_json());
  CHECK(f["spectra"]["sensors"]["t"] == json({4.5}));
  CHECK(f["spectra"]["sensors"]["bin_hz"] == 0.5);
  CHECK(f["spectra"]["sensors"]["power"][1][0] == json({10.0, 20.0, 30.0}));
  CHECK(f["spectra"]["motors"]["power"][0].size() == 2);
  CHECK(f["spectra"]["motors"]["power"][0][1] == json({7.0, 8.0, 9.0}));
  // Bounded: columns beyond kMaxColumnsPerFrame in one frame are counted, not kept.
  for (std::size_t k = 0; k < LiveRobot::kMaxColumnsPerFrame + 3; ++k) {
    r.spectrum(true, 6.0 + k, motors, 3, 0.5);
  }
  const json g = json::parse(r.frame_json());
  CHECK(g["spectra"]["motors"]["t"].size() == LiveRobot::kMaxColumnsPerFrame);
  CHECK(g["dropped"]["spectra"] == 3);
  CHECK(json::parse(r.frame_json())["spectra"]["sensors"]["t"].empty());
}

TEST_CASE("ALiveFrameCarriesTheControllersAnswersAndWhatIsInForce", "[dashboard]") {
  LiveRobot r("S", 1, 1, 4);
  hk::dashboard::ParameterAnswer a;
  a.step = 120;
  a.t = 2.4;
  a.name = "eps_c";
  a.result = "applied";
  a.value = 0.05;
  a.applied = true;
  r.parameter(a);
  hk::dashboard::ParameterAnswer refused = a;
  refused.value = 99;
  refused.result = "rejected (out of range)";
  refused.applied = false;
  r.parameter(refused);
  CHECK(r.has_news());
  const json f = json::parse(r.frame_json());
  REQUIRE(f["params"]["answers"].size() == 2);
  CHECK(f["params"]["answers"][0]["step"] == 120);
  CHECK(f["params"]["answers"][1]["result"] == "rejected (out of range)");
  CHECK(f["params"]["in_force"]["eps_c"] == 0.05);  // the refused value is not in force
  CHECK(f["params"]["answers"][0]["change"] == true);
  CHECK(f["params"]["answers"][1]["change"] == false);
  // A listing is no change; the same value applied again is none either; a new value is one.
  hk::dashboard::ParameterAnswer listed = a;
  listed.name = "eps_a";
  listed.listing = true;
  r.parameter(listed);
  r.parameter(a);
  a.value = 0.07;
  r.parameter(a);
  const json changes = json::parse(r.frame_json());
  CHECK(changes["params"]["answers"][0]["change"] == false);
  CHECK(changes["params"]["answers"][1]["change"] == false);
  CHECK(changes["params"]["answers"][2]["change"] == true);
  CHECK(changes["params"]["in_force"]["eps_a"] == 0.05);
  // Bounded: a controller answering with ever new names fills at most kMaxParameters entries.
  for (std::size_t k = 0; k < LiveRobot::kMaxParameters + 10; ++k) {
    a.name = "p" + std::to_string(k);
    r.parameter(a);
  }
  const json g = json::parse(r.frame_json());
  CHECK(g["params"]["in_force"].size() == LiveRobot::kMaxParameters);
  CHECK(g["params"]["answers"].size() == LiveRobot::kMaxAnswersPerFrame);
  CHECK(g["dropped"]["params"] == LiveRobot::kMaxParameters + 10 - LiveRobot::kMaxAnswersPerFrame);
}
