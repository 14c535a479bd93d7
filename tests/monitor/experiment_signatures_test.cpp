// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "hk/monitor/experiment_signatures.hpp"
#include "hk/monitor/record_table.hpp"

using namespace hk::monitor;

namespace {
constexpr double kTwoPi = 6.283185307179586;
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

namespace {

enum class DetA { kFallsAndRecovers, kOnlyFalls, kNoise };

// Records of a synthetic basin run at 50 Hz: 100 s near the centre, 6 laps on a 2 m circle (60 s),
// 140 s near the centre again; motors quiet for 2 s, then active; det A as `det`. The body turns
// at 4 rad/s about its own x axis in the first half of the laps and about axes wandering through
// its xy plane in the second half.
std::string basin_records(const std::string& name, DetA det) {
  const std::string dir = "signatures_" + name;
  std::filesystem::create_directories(dir);
  std::ofstream motors(dir + "/motors.csv"), pose(dir + "/pose.csv"), state(dir + "/state.csv");
  motors << "seq,t,y0,y1,y2\n";
  pose << "seq,t,px,py,qw,qx,qy,qz,wx,wy,wz\n";
  state << "step,seq,t,det_A\n";
  unsigned noise = 12345;
  for (int k = 0; k < 300 * 50; ++k) {
    const double t = k * 0.02;
    const double y = t < 2 ? 0.01 : 0.5 * std::sin(t);
    motors << k << ',' << t << ',' << y << ',' << -y << ',' << y << '\n';
    const bool circling = t >= 100 && t < 160;
    const double a = kTwoPi * 0.1 * (t - 100);
    const double axis = t < 130 ? 0.0 : kTwoPi * 0.1 * (t - 130);  // the identity orientation
    pose << k << ',' << t << ',' << (circling ? 2 * std::cos(a) : 0.1 * std::sin(0.3 * t)) << ','
         << (circling ? 2 * std::sin(a) : 0.05) << ",1,0,0,0," << 4 * std::cos(axis) << ','
         << 4 * std::sin(axis) << ",0\n";
    if (k % 5 != 0) continue;
    double d = 0.2;
    if (det == DetA::kNoise) {
      noise = noise * 1103515245u + 12345u;
      d = 0.1 + 0.1 * static_cast<double>(noise % 1000) / 1000.0;
    } else if (t >= 100) {
      const double during = 0.2 * std::pow(0.1, std::min(1.0, (t - 100) / 60));
      d = t < 160 || det == DetA::kOnlyFalls ? during : std::min(0.2, 0.02 + 0.009 * (t - 160));
    }
    state << k << ',' << k << ',' << t << ',' << d << '\n';
  }
  return dir;
}

double value_of(const std::vector<Signature>& s, const std::string& name, bool* holds) {
  for (const auto& g : s) {
    if (g.name == name) {
      *holds = g.holds();
      return g.value;
    }
  }
  FAIL("no signature " << name);
  return 0;
}

}  // namespace

TEST_CASE("BasinSignaturesNeedCirculationAndDetAFallingAndRecovering", "[monitor][signatures]") {
  bool holds = false;
  std::vector<EpisodeSpan> episodes;
  const auto good = experiment_signatures(
      "sphere-axis-basin", basin_records("good", DetA::kFallsAndRecovers), {}, &episodes);
  // One episode, half about a fixed body axis, half about axes spread in a plane (0.5): between.
  REQUIRE(episodes.size() == 1);
  CHECK(episodes[0].axis_fixity > 0.6);
  CHECK(episodes[0].axis_fixity < 0.9);
  for (const auto& g : good) {
    INFO(g.name << " = " << g.value);
    CHECK(g.holds());
  }
  CHECK(value_of(good, "circulation_laps", &holds) >= 4);
  std::filesystem::remove_all("signatures_good");
  const auto falls =
      experiment_signatures("sphere-axis-basin", basin_records("falls", DetA::kOnlyFalls), {});
  CHECK(value_of(falls, "det_A_fall_in_circulation", &holds) > 2);
  CHECK(holds);
  value_of(falls, "det_A_recovery_after_circulation", &holds);
  CHECK_FALSE(holds);
  std::filesystem::remove_all("signatures_falls");
  const auto noise =
      experiment_signatures("sphere-axis-basin", basin_records("noise", DetA::kNoise), {});
  value_of(noise, "det_A_fall_in_circulation", &holds);
  CHECK_FALSE(holds);
  value_of(noise, "det_A_recovery_after_circulation", &holds);
  CHECK_FALSE(holds);
  std::filesystem::remove_all("signatures_noise");
}

// The frozen-C control reads det A over the episode it is given, not over the episodes it finds:
// a run that circulates with det A only falling fails for recovery whichever episode it finds,
// and a given window over the good run's fall and rise holds.
TEST_CASE("FrozenControlMeasuresDetAOverTheGivenEpisode", "[monitor][signatures]") {
  bool holds = false;
  const std::string good = basin_records("frozen_good", DetA::kFallsAndRecovers);
  std::vector<EpisodeSpan> spans;
  experiment_signatures("sphere-axis-basin", good, {}, &spans);
  REQUIRE(spans.size() == 1);
  CHECK(spans[0].start_s >= 100);  // a lap or two in: the first laps set the radius
  CHECK(spans[0].start_s < 125);
  CHECK(spans[0].end_s == Approx(160).margin(10.1));
  CHECK(spans[0].laps >= 4);
  CHECK(spans[0].recovery_window);
  CHECK(spans[0].start_seq == static_cast<std::uint64_t>(std::lround(spans[0].start_s / 0.02)));
  CHECK(spans[0].fall > 2);  // this episode's own det A figures, as the signatures measure them
  CHECK(spans[0].recovery > 2);
  SignatureOptions frozen;
  frozen.frozen_episode_start_s = 100;
  frozen.frozen_episode_end_s = 160;
  value_of(experiment_signatures("sphere-axis-basin", good, frozen),
           "det_A_recovery_after_circulation", &holds);
  CHECK(holds);
  frozen.frozen_episode_start_s = 200;  // after the recovery: det A flat at 0.2
  frozen.frozen_episode_end_s = 240;
  value_of(experiment_signatures("sphere-axis-basin", good, frozen),
           "det_A_recovery_after_circulation", &holds);
  CHECK_FALSE(holds);
  std::filesystem::remove_all(good);
  const std::string falls = basin_records("frozen_falls", DetA::kOnlyFalls);
  frozen.frozen_episode_start_s = 100;
  frozen.frozen_episode_end_s = 160;
  const auto f = experiment_signatures("sphere-axis-basin", falls, frozen);
  CHECK(value_of(f, "det_A_fall_in_circulation", &holds) > 2);
  value_of(f, "det_A_recovery_after_circulation", &holds);
  CHECK_FALSE(holds);
  frozen.frozen_episode_end_s = 90;
  CHECK_THROWS(experiment_signatures("sphere-axis-basin", falls, frozen));
  frozen.frozen_episode_end_s = 160;
  CHECK_THROWS(experiment_signatures("sphere-axis-flat", falls, frozen));
  std::filesystem::remove_all(falls);
}

namespace {

// A sphere run of 300 s at 50 Hz at rest, whose motors are `quiet` except `loud` in [from, to) of
// the run's length.
std::string sphere_records(const std::string& name, double from, double to) {
  const std::string dir = "signatures_" + name;
  std::filesystem::create_directories(dir);
  std::ofstream motors(dir + "/motors.csv"), pose(dir + "/pose.csv");
  motors << "seq,t,y0,y1,y2\n";
  pose << "seq,t,px,py,qw,qx,qy,qz,wx,wy,wz\n";
  const int frames = 300 * 50;
  for (int k = 0; k < frames; ++k) {
    const double t = k * 0.02, share = static_cast<double>(k) / frames;
    const double y = (share >= from && share < to ? 0.5 : 0.01) * std::sin(3 * t);
    motors << k << ',' << t << ',' << y << ',' << y << ',' << y << '\n';
    pose << k << ',' << t << ",0,0,1,0,0,0,0,0,0\n";
  }
  return dir;
}

}  // namespace

TEST_CASE("ActivityMustHaveEmergedByTheEnd", "[monitor][signatures]") {
  bool holds = false;
  const auto emerged =
      experiment_signatures("sphere-axis-flat", sphere_records("late", 0.9, 1.0), {});
  CHECK(value_of(emerged, "activity_emerges", &holds) > 10);
  CHECK(holds);
  std::filesystem::remove_all("signatures_late");
  // Active in the middle and quiet again in the last tenth: activity has not emerged.
  const auto gone =
      experiment_signatures("sphere-axis-flat", sphere_records("middle", 0.2, 0.8), {});
  CHECK(value_of(gone, "activity_emerges", &holds) < 2);
  CHECK_FALSE(holds);
  std::filesystem::remove_all("signatures_middle");
}

namespace {

// A synthetic Exp. II run of 600 s: y0's spectrum (0.5 s hop, bins every 0.5 Hz to 10 Hz) peaks
// at 0.5 Hz, but three times (at 100, 250 and 400 s) jumps to 3 Hz within 2 s and decays over
// 25 s; |xi| is 1, or 2 during the jumps when `error_in_jumps`.
std::string wandering_records(const std::string& name, bool error_in_jumps) {
  const std::string dir = "signatures_" + name;
  std::filesystem::create_directories(dir);
  std::ofstream grid(dir + "/spectrogram_y0.csv"), state(dir + "/state.csv");
  grid << "t,f,power\n";
  state << "step,seq,t,xi_norm\n";
  const auto peak_hz = [](double t) {
    for (double start : {100.0, 250.0, 400.0}) {
      if (t >= start && t < start + 2) return 0.5 + 2.5 * (t - start) / 2;
      if (t >= start + 2 && t < start + 27) return 3.0 - 2.5 * (t - start - 2) / 25;
    }
    return 0.5;
  };
  for (int w = 4; w < 1200; ++w) {
    const double t = 0.5 * w;
    const double hz = std::round(peak_hz(t) * 2) / 2;
    for (int b = 0; b <= 20; ++b)
      grid << t << ',' << 0.5 * b << ',' << (0.5 * b == hz ? 10 : 1) << '\n';
  }
  for (int k = 0; k < 600 * 10; ++k) {
    const double t = 0.1 * k;
    const bool jump = peak_hz(t) > 0.75;
    state << 5 * k << ',' << 5 * k << ',' << t << ',' << (error_in_jumps && jump ? 2.0 : 1.0)
          << '\n';
  }
  return dir;
}

}  // namespace

TEST_CASE("WanderingNeedsDecayingJumpsWithMoreModelErrorInThem", "[monitor][signatures]") {
  bool holds = false;
  const std::string good = wandering_records("wandering_good", true);
  const auto g = experiment_signatures("wheeled-wandering", good, {});
  CHECK(value_of(g, "decaying_jumps_per_10_min", &holds) == Approx(3).margin(0.1));
  CHECK(holds);
  CHECK(value_of(g, "model_error_during_jumps", &holds) > 1.2);
  CHECK(holds);
  std::filesystem::remove_all(good);
  const std::string flat = wandering_records("wandering_flat", false);
  const auto f = experiment_signatures("wheeled-wandering", flat, {});
  value_of(f, "decaying_jumps_per_10_min", &holds);
  CHECK(holds);
  value_of(f, "model_error_during_jumps", &holds);  // an error the jumps do not raise: chance
  CHECK_FALSE(holds);
  std::filesystem::remove_all(flat);
}

namespace {

// A synthetic snake run of 300 s at 50 Hz with 10 joints: quiet for 20 s, then either a wave
// (joint k at 0.4 sin(phi(t) - 0.7 k), phi about 1.1 Hz wandering by a random walk) or each joint
// on its own with the same RMS; the body moves `travel_m` along x; A's third singular value
// crosses 0.4 at `learnt_step`.
std::string snake_records(const std::string& name, bool wave, double travel_m, int learnt_step) {
  const std::string dir = "signatures_" + name;
  std::filesystem::create_directories(dir);
  std::ofstream motors(dir + "/motors.csv"), sensors(dir + "/sensors.csv"), pose(dir + "/pose.csv"),
      state(dir + "/state.csv");
  motors << "seq,t";
  sensors << "seq,t";
  for (int j = 0; j < 10; ++j) {
    motors << ",y" << j;
    sensors << ",x" << j;
  }
  motors << '\n';
  sensors << '\n';
  pose << "seq,t,px,py\n";
  state << "step,seq,t,sv2\n";
  unsigned noise = 99;
  const auto uniform = [&noise] {
    noise = noise * 1103515245u + 12345u;
    return static_cast<double>((noise >> 8) % 20001) / 10000.0 - 1.0;
  };
  double phase = 0;
  for (int k = 0; k < 300 * 50; ++k) {
    const double t = k * 0.02;
    phase += kTwoPi * 1.1 * 0.02 + 0.3 * uniform();
    motors << k << ',' << t;
    sensors << k << ',' << t;
    for (int j = 0; j < 10; ++j) {
      const double x = t < 20 ? 0.01 * uniform()
                       : wave ? 0.4 * std::sin(phase - 0.7 * j) + 0.02 * uniform()
                              : 0.49 * uniform();
      motors << ',' << x;
      sensors << ',' << x;
    }
    motors << '\n';
    sensors << '\n';
    pose << k << ',' << t << ',' << travel_m * t / 300 << ",0\n";
    if (k % 5 == 0)
      state << k << ',' << k << ',' << t << ',' << (k >= learnt_step ? 0.5 : 0.1) << '\n';
  }
  return dir;
}

}  // namespace

TEST_CASE("SnakeSignaturesNeedAHeldWaveTravelAndAnEarlyModel", "[monitor][signatures][snake]") {
  bool holds = false;
  const auto good = experiment_signatures("snake-collective-modes",
                                          snake_records("snake_wave", true, 3, 500), {});
  CHECK(value_of(good, "longest_held_mode_s", &holds) > 250);
  CHECK(holds);
  CHECK(value_of(good, "held_phase_locking", &holds) > 0.9);
  CHECK(holds);
  CHECK(value_of(good, "wave_time_s", &holds) > 250);
  CHECK(holds);
  CHECK(value_of(good, "wave_leading_share_excess", &holds) > 0.2);
  CHECK(holds);
  CHECK(value_of(good, "travel_m", &holds) == Approx(3).margin(0.01));
  CHECK(holds);
  CHECK(value_of(good, "third_model_direction_learnt_at_step", &holds) == 500);
  CHECK(holds);
  CHECK(value_of(good, "activity_emerges", &holds) > 10);
  CHECK(holds);
  // As active, each joint on its own, moving as far as strong babbling does (0.5 m), the model
  // never learning a third direction.
  const auto babbling = experiment_signatures(
      "snake-collective-modes", snake_records("snake_noise", false, 0.5, 1 << 30), {});
  for (const char* name :
       {"longest_held_mode_s", "held_phase_locking", "wave_time_s", "wave_leading_share_excess",
        "travel_m", "third_model_direction_learnt_at_step"}) {
    INFO(name);
    value_of(babbling, name, &holds);
    CHECK_FALSE(holds);
  }
  // The snake of 20 joints is measured the same way.
  const auto twenty =
      experiment_signatures("snake-twenty-joints", snake_records("snake_wave", true, 3, 500), {});
  REQUIRE(twenty.size() == good.size());
  for (std::size_t i = 0; i < good.size(); ++i) {
    CHECK(twenty[i].name == good[i].name);
    CHECK(twenty[i].value == good[i].value);
    CHECK(twenty[i].threshold == good[i].threshold);
  }
  std::filesystem::remove_all("signatures_snake_wave");
  std::filesystem::remove_all("signatures_snake_noise");
}
