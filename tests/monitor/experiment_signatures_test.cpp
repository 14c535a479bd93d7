// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hk/monitor/experiment_signatures.hpp"
#include "hk/monitor/record_table.hpp"

using namespace hk::monitor;

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

TEST_CASE("HeldModesFindStretchesOfOneFrequency", "[monitor][signatures]") {
  // 0.5 s hops: 1 Hz for 20 s, a 3 s blip at 6 Hz, 2 Hz for 10 s, 0 Hz (resting) for 30 s.
  std::vector<double> t, hz;
  auto add = [&](double f, double seconds) {
    for (int i = 0; i < seconds * 2; ++i) {
      t.push_back(t.empty() ? 0.0 : t.back() + 0.5);
      hz.push_back(f);
    }
  };
  add(1.0, 20);
  add(6.0, 3);
  add(2.0, 10);
  add(0.0, 30);
  const auto modes = held_modes(t, hz, 5.0, 0.1, 0.05);
  REQUIRE(modes.size() == 2);
  CHECK(modes[0].hz == 1.0);
  CHECK(modes[0].duration_s() == Approx(19.5));
  CHECK(modes[1].hz == 2.0);
  CHECK(distinct_frequencies(modes, 0.1) == 2);
  CHECK(distinct_frequencies({{0, 10, 1.0}, {20, 30, 1.05}}, 0.1) == 1);
}

TEST_CASE("CirculationCountsTurnsAtConstantRadius", "[monitor][signatures]") {
  // 30 s wandering near the centre, then 60 s on a 1.5 m circle at 0.1 turns/s.
  std::vector<double> t, x, y;
  for (int i = 0; i < 9000; ++i) {
    const double s = i * 0.01;
    t.push_back(s);
    if (s < 30) {
      x.push_back(0.2 * std::sin(s));
      y.push_back(0.1 * std::cos(3 * s));
    } else {
      x.push_back(1.5 * std::cos(kTwoPi * 0.1 * (s - 30)));
      y.push_back(1.5 * std::sin(kTwoPi * 0.1 * (s - 30)));
    }
  }
  const Circulation c = circulation(t, x, y, 10.0, 0.15, 0.3);
  // The first qualifying window still holds a few points of the wandering before: up to half a
  // turn more, and a start a little early.
  CHECK(c.turns == Approx(6.0).margin(0.6));
  CHECK(c.radius_m == Approx(1.5).margin(0.05));
  CHECK(c.start_s == Approx(30).margin(0.5));
  // A straight line through the centre is no circulation.
  std::vector<double> lx(t.size()), ly(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) lx[i] = -2 + 0.04 * t[i];
  CHECK(circulation(t, lx, ly, 10.0, 0.15, 0.3).turns < 0.01);
}

TEST_CASE("BlockVariances", "[monitor][signatures]") {
  const auto v = block_variances({1, -1, 1, -1, 5, 5, 5, 5, 9}, 4);
  REQUIRE(v.size() == 2);
  CHECK(v[0] == Approx(1.0));
  CHECK(v[1] == Approx(0.0));
}

TEST_CASE("RecordTableReadsColumnsAndNamesBadLines", "[monitor][signatures]") {
  const std::string path = "record_table_test.csv";
  {
    std::ofstream f(path);
    f << "t,f,power\n0,0.5,1\n0,1,2\n\n0.5,0.5,3\n";
  }
  const RecordTable t = RecordTable::load(path);
  CHECK(t.rows() == 3);
  CHECK(t.column("power") == std::vector<double>{1, 2, 3});
  CHECK_THROWS_WITH(t.column("nope"), Catch::Contains("no column 'nope'"));
  {
    std::ofstream f(path);
    f << "a,b\n1,2\n3\n";
  }
  CHECK_THROWS_WITH(RecordTable::load(path), Catch::Contains(":3:"));
  {
    std::ofstream f(path);
    f << "a,b\n1,x\n";
  }
  CHECK_THROWS_WITH(RecordTable::load(path), Catch::Contains(":2:"));
  std::remove(path.c_str());
  CHECK_THROWS(RecordTable::load(path));
}

TEST_CASE("UnknownExperimentIsRefused", "[monitor][signatures]") {
  CHECK_THROWS_WITH(experiment_signatures("no-such", ".", {}), Catch::Contains("no-such"));
}
