// SPDX-License-Identifier: Apache-2.0
// Circulation episodes and det A through them (circulation_laps.hpp) on synthetic paths and
// models: laps either way, a radius that varies, a det A that falls and recovers, one that only
// falls, one that is noise.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "hk/monitor/circulation_laps.hpp"

using namespace hk::monitor;

namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Path {
  std::vector<double> t, x, y;
  // `seconds` at 50 Hz on a circle of `radius` (times 1 + wobble sin), `turns_per_s` (negative:
  // clockwise).
  void circle(double seconds, double radius, double turns_per_s, double wobble = 0) {
    const double start = t.empty() ? 0.0 : t.back() + 0.02;
    const double phase = x.empty() ? 0.0 : std::atan2(y.back(), x.back());
    for (int i = 0; i < seconds * 50; ++i) {
      const double s = i * 0.02;
      const double a = phase + kTwoPi * turns_per_s * s;
      const double r = radius * (1 + wobble * std::sin(0.7 * s));
      t.push_back(start + s);
      x.push_back(r * std::cos(a));
      y.push_back(r * std::sin(a));
    }
  }
  void wander(double seconds) {
    const double start = t.empty() ? 0.0 : t.back() + 0.02;
    for (int i = 0; i < seconds * 50; ++i) {
      t.push_back(start + i * 0.02);
      x.push_back(0.1 * std::sin(i * 0.01));
      y.push_back(0.05);
    }
  }
};

}  // namespace

TEST_CASE("LapsAreCountedEitherWay", "[monitor][signatures]") {
  const double speed = GENERATE(0.1, -0.1);
  Path p;
  p.wander(20);
  p.circle(60.5, 2.0, speed);  // six turns: the first lap begins in the wandering
  const auto l = laps(p.t, p.x, p.y);
  REQUIRE(l.size() >= 5);
  for (std::size_t i = l.size() - 5; i < l.size(); ++i)
    CHECK(l[i].direction == (speed > 0 ? 1 : -1));
  const auto e = circulation_episodes(l, 0.10, 3, 0.3);
  REQUIRE(e.size() == 1);
  CHECK(e[0].laps >= 4);
  CHECK(e[0].laps <= 6);
  CHECK(e[0].radius_m == Approx(2.0).epsilon(0.01));
  CHECK(e[0].start_s >= 19.0);
}

TEST_CASE("CirculationNeedsAConstantRadius", "[monitor][signatures]") {
  Path steady, wobbly;
  steady.circle(40, 1.5, 0.1, 0.05);  // +-5 %: within +-10 %
  wobbly.circle(40, 1.5, 0.1, 0.2);   // +-20 %
  CHECK(circulation_episodes(laps(steady.t, steady.x, steady.y), 0.10, 3, 0.3).size() == 1);
  CHECK(circulation_episodes(laps(wobbly.t, wobbly.x, wobbly.y), 0.10, 3, 0.3).empty());
  Path tiny;  // turning on the spot near the centre is no circulation
  tiny.circle(40, 0.1, 0.2);
  CHECK(circulation_episodes(laps(tiny.t, tiny.x, tiny.y), 0.10, 3, 0.3).empty());
  Path drifting;  // 12 laps while the radius drifts from 2 to 2.8 m: one episode
  for (int lap = 0; lap < 12; ++lap) drifting.circle(10, 2.0 + 0.07 * lap, 0.1);
  const auto d = circulation_episodes(laps(drifting.t, drifting.x, drifting.y), 0.10, 3, 0.3);
  REQUIRE(d.size() == 1);
  CHECK(d[0].laps >= 10);
  Path back_and_forth;  // three laps one way, then three back: two episodes of three, not six
  back_and_forth.circle(30, 2.0, 0.1);
  back_and_forth.circle(30, 2.0, -0.1);
  const auto e = circulation_episodes(laps(back_and_forth.t, back_and_forth.x, back_and_forth.y),
                                      0.10, 3, 0.3);
  for (const auto& episode : e) CHECK(episode.laps <= 3);
}

TEST_CASE("DetAThroughAnEpisode", "[monitor][signatures]") {
  CirculationEpisode e;
  e.start_s = 100;
  e.end_s = 160;
  std::vector<double> t, falls_recovers, only_falls, noise;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  for (int i = 0; i < 2500; ++i) {
    const double s = i * 0.1;
    t.push_back(s);
    // 0.2 before, falling to 0.02 during the episode, back to 0.2 within 20 s after it.
    const double during = 0.2 * std::pow(0.1, std::clamp((s - 100) / 60, 0.0, 1.0));
    const double after = s > 160 ? std::min(0.2, 0.02 + 0.009 * (s - 160)) : during;
    falls_recovers.push_back(s > 160 ? -after : -during);  // the sign does not matter
    only_falls.push_back(s > 160 ? 0.02 : during);
    noise.push_back(0.1 * u(rng));
  }
  const auto a = det_a_through(t, falls_recovers, e, 5, 30);
  CHECK(a.fall() > 5);
  CHECK(a.recovery() > 5);
  const auto b = det_a_through(t, only_falls, e, 5, 30);
  CHECK(b.fall() > 5);
  CHECK(b.recovery() < 1.2);
  const auto c = det_a_through(t, noise, e, 5, 30);
  CHECK(c.fall() < 1.5);
  CHECK(c.recovery() < 2);
  CirculationEpisode last = e;
  last.end_s = 240;  // the run ends 10 s after it: no recovery can be seen
  CHECK(std::isnan(det_a_through(t, falls_recovers, last, 5, 30).highest_after));
}
