// SPDX-License-Identifier: Apache-2.0
// TickPhase against simulated plants: each sends a frame every period of its own clock (with a
// jitter of arrival), the loop ticks at its deadlines, and at each tick takes each robot's newest
// frame. A frame is lost when a newer one of its robot arrives before the tick that would take it
// (two in one tick); a tick is empty for a robot when none arrived since the one before.
#include "hk/common/tick_phase.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

using hk::common::TickPhase;

namespace {

constexpr std::int64_t kPeriod = 20'000'000;  // 50 Hz

struct Plant {
  std::int64_t first_ns;             // its first frame
  double period_ns;                  // its own clock's period
  std::int64_t stop_ns = 0;          // no frames from then on (0: never)
  std::int64_t resume_ns = 0;        // frames again from then on,
  std::int64_t resume_shift_ns = 0;  // this much later in its period
  std::int64_t jitter_ns = -1;       // its arrivals' jitter (-1: the run's)
};

// Frame j of `p` on its own schedule; `silent` when it is not sent.
std::int64_t frame_time(const Plant& p, std::int64_t j, bool& silent) {
  const std::int64_t t =
      p.first_ns + static_cast<std::int64_t>(p.period_ns * static_cast<double>(j));
  silent = p.stop_ns > 0 && t >= p.stop_ns && (p.resume_ns == 0 || t < p.resume_ns);
  return p.resume_ns > 0 && t >= p.resume_ns ? t + p.resume_shift_ns : t;
}

struct Outcome {
  int rephases = 0;
  int lost = 0;
  int empty = 0;                              // robot-ticks without a frame after the robot's first
  std::int64_t smallest_margin_ns = kPeriod;  // over the run's second half
  std::int64_t last_margin_ns = 0;
};

// `follow`: apply the rephases after the first (false: the loop follows the first frames only).
Outcome simulate(const std::vector<Plant>& plants, int ticks, std::int64_t jitter_ns,
                 bool follow = true) {
  TickPhase phase(kPeriod, static_cast<int>(plants.size()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto jitter = [&](const Plant& p) {
    return static_cast<std::int64_t>(
        unit(rng) * static_cast<double>(p.jitter_ns >= 0 ? p.jitter_ns : jitter_ns));
  };
  std::vector<std::int64_t> frame(plants.size(), 0);  // index of each plant's next frame
  std::vector<std::int64_t> next_at(plants.size());
  std::vector<bool> silent(plants.size(), false);
  std::vector<bool> heard(plants.size(), false);
  for (std::size_t i = 0; i < plants.size(); ++i) {
    bool quiet = false;
    next_at[i] = frame_time(plants[i], 0, quiet) + jitter(plants[i]);
    silent[i] = quiet;
  }
  Outcome out;
  std::int64_t previous = 0, tick = kPeriod;
  for (int k = 0; k < ticks; ++k) {
    for (std::size_t i = 0; i < plants.size(); ++i) {
      int arrived = 0;
      std::int64_t newest = 0;
      while (next_at[i] <= tick) {
        if (next_at[i] > previous && !silent[i]) {
          ++arrived;
          newest = next_at[i];
        }
        ++frame[i];
        bool quiet = false;
        next_at[i] = frame_time(plants[i], frame[i], quiet) + jitter(plants[i]);
        silent[i] = quiet;
      }
      if (arrived > 0) {
        phase.arrived(static_cast<int>(i), newest);
        out.lost += arrived - 1;
        heard[i] = true;
      } else if (heard[i] && !silent[i]) {
        ++out.empty;
      }
    }
    std::int64_t anchor = 0;
    std::int64_t next = tick + kPeriod;
    if (phase.rephase(tick, anchor) && (follow || out.rephases == 0)) {
      ++out.rephases;
      // FixedRateLoop::rephase: the first anchor + j P after now.
      std::int64_t j = (tick - anchor) / kPeriod;
      if (anchor + j * kPeriod > tick) --j;
      next = anchor + (j + 1) * kPeriod;
    }
    if (k >= ticks / 2)
      out.smallest_margin_ns = std::min(out.smallest_margin_ns, phase.margin_ns());
    out.last_margin_ns = phase.margin_ns();
    previous = tick;
    tick = next;
  }
  return out;
}

}  // namespace

TEST_CASE("TheLoopTicksHalfAPeriodAfterOnePlantsFrames", "[tick_phase]") {
  // The plant's frames arrive 1 ms before the loop's first deadlines: every tick races them.
  const Outcome o = simulate({{kPeriod - 1'000'000, double(kPeriod)}}, 2000, 300'000);
  CHECK(o.rephases == 1);
  CHECK(o.lost == 0);
  CHECK(o.empty <= o.rephases);  // a rephase may end one period early, once
  CHECK(o.smallest_margin_ns >= kPeriod / 2 - 300'000);
}

TEST_CASE("TheTicksFollowAPlantWhoseClockDrifts", "[tick_phase]") {
  // 100 ppm fast (2 us a period): two whole periods of drift in 20000 ticks (400 s).
  const std::vector<Plant> drifting{{5'000'000, kPeriod * (1 - 100e-6)}};
  const Outcome o = simulate(drifting, 20000, 300'000);
  INFO("rephases " << o.rephases << ", lost " << o.lost << ", empty " << o.empty);
  CHECK(o.rephases >= 3);
  CHECK(o.lost == 0);
  CHECK(o.empty <= o.rephases);  // a rephase may end one period early, once
  CHECK(o.smallest_margin_ns >= kPeriod / 8 - 300'000);
  // Following the first frames only, the drift brings the frames onto the ticks.
  const Outcome once = simulate(drifting, 20000, 300'000, false);
  INFO("following once: lost " << once.lost << ", empty " << once.empty);
  CHECK(once.lost + once.empty > 20);
}

TEST_CASE("TheLoopTicksBetweenTwoPlants", "[tick_phase]") {
  // Phases 0 and 6 ms: the widest gap is 6 .. 20 ms, its middle 13 ms, 7 ms from either.
  const Outcome o = simulate({{0, double(kPeriod)}, {6'000'000, double(kPeriod)}}, 2000, 0);
  CHECK(o.rephases == 1);
  CHECK(o.lost == 0);
  CHECK(o.empty <= o.rephases);  // a rephase may end one period early, once
  CHECK(o.smallest_margin_ns == 7'000'000);
}

TEST_CASE("APlantThatStartsOnTheTicksPhaseMovesThem", "[tick_phase]") {
  // Plant 0 at phase 0: ticks at 10 ms. Plant 1 starts at 2 s, 0.5 ms after the ticks.
  const std::vector<Plant> plants{{0, double(kPeriod)}, {2'010'500'000, double(kPeriod)}};
  const Outcome o = simulate(plants, 2000, 0);
  CHECK(o.rephases == 2);
  CHECK(o.lost == 0);
  CHECK(o.smallest_margin_ns == 5'250'000);  // the gaps 0 .. 10.5 and 10.5 .. 20 ms
}

TEST_CASE("ArrivalsJitteringAboutTheMarginMoveTheTicks", "[tick_phase]") {
  // Plant 0 at phase 0, without jitter: ticks at 10 ms. Plant 1 from 2 s at 11.3 ms plus up to
  // 2 ms: 1.3 to 3.3 ms after the ticks, within P / 8 (2.5 ms) in 60 % of them, seldom ten in a
  // row.
  std::vector<Plant> plants{{0, double(kPeriod), 0, 0, 0, 0},
                            {2'011'300'000, double(kPeriod), 0, 0, 0, 2'000'000}};
  const Outcome o = simulate(plants, 250, 0);
  CHECK(o.rephases == 2);
  CHECK(o.lost == 0);
  CHECK(o.last_margin_ns >= 5'000'000);
}

TEST_CASE("PlantsAllOverThePeriodMoveNothing", "[tick_phase]") {
  // Ten plants 2 ms apart: no tick phase is far from all of them, so none is chased.
  std::vector<Plant> plants;
  for (int i = 0; i < 10; ++i) plants.push_back({i * 2'000'000 + 100'000, double(kPeriod)});
  const Outcome o = simulate(plants, 3000, 200'000);
  CHECK(o.rephases == 1);
}

TEST_CASE("AfterASilenceTheTicksMoveToTheNewFrames", "[tick_phase]") {
  // The plant stops at 2 s and comes back at 3 s, 10 ms later in its period: on the ticks (a
  // restart).
  std::vector<Plant> plants{{3'000'000, double(kPeriod), 2'000'000'000, 3'000'000'000, 10'000'000}};
  const Outcome o = simulate(plants, 500, 0);
  CHECK(o.rephases == 2);
  CHECK(o.lost == 0);
  CHECK(o.last_margin_ns == kPeriod / 2);
}

TEST_CASE("ATickPhaseNeedsAPeriodAndARobot", "[tick_phase]") {
  CHECK_THROWS_AS(TickPhase(0, 1), std::invalid_argument);
  CHECK_THROWS_AS(TickPhase(kPeriod, 0), std::invalid_argument);
  TickPhase p(kPeriod, 1);
  p.arrived(5, 1000);  // not a robot: ignored
  std::int64_t anchor = 0;
  CHECK_FALSE(p.rephase(kPeriod, anchor));
}
