// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hk/monitor/robot_analysis.hpp"

using hk::monitor::AnalysisSettings;
using hk::monitor::RobotAnalysis;
using hk::monitor::SpectrumKind;

namespace {
constexpr double kTwoPi = 6.283185307179586;

AnalysisSettings settings() {
  AnalysisSettings s;
  s.sensors = {4.0, 1.0};  // 4 s windows, 1 s hop
  s.motors = {2.0, 0.5};
  s.fallback_sample_rate_hz = 10.0;  // wrong on purpose: the frames' simulated time says 50 Hz
  return s;
}
}  // namespace

TEST_CASE("SampleRateComesFromTheFramesSimulatedTime", "[monitor][analysis]") {
  RobotAnalysis a(2, 1, settings());
  int sensor_spectra = 0, motor_spectra = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const double t = 0.02 * static_cast<double>(k);
    const double x[2] = {std::sin(kTwoPi * 1.5 * t), std::cos(kTwoPi * 4.0 * t)};
    const double y[1] = {std::sin(kTwoPi * 2.0 * t)};
    if (a.add_sensors(k, t, x, 2)) {
      ++sensor_spectra;
      CHECK(a.spectra(SpectrumKind::kSensors)[0]->dominant_hz() == Approx(1.5));
      CHECK(a.spectra(SpectrumKind::kSensors)[1]->dominant_hz() == Approx(4.0));
    }
    if (a.add_motors(k, y, 1)) {
      ++motor_spectra;
      CHECK(a.spectra(SpectrumKind::kMotors)[0]->dominant_hz() == Approx(2.0));
    }
  }
  CHECK(a.sample_rate_hz() == Approx(50.0));
  CHECK(sensor_spectra == (1000 - 200) / 50 + 1);
  CHECK(motor_spectra == (1000 - 100) / 25 + 1);
  CHECK(a.spectrum_time_s(SpectrumKind::kSensors) == Approx(0.02 * 999).margin(0.02 * 50));
  CHECK(a.counters().missed_sensor_frames == 0);
}

TEST_CASE("ARateFromTheWireSizesTheSpectraOnlyWithinBounds", "[monitor][analysis][hostile]") {
  const double x[2] = {0.1, 0.2};
  // Two frames a nanosecond apart: 1e9 Hz would ask for 4e9 samples a window. Refused, counted;
  // the spectra keep the fallback rate and go on.
  RobotAnalysis fast(2, 1, settings());
  fast.add_sensors(0, 0.0, x, 2);
  fast.add_sensors(1, 1e-9, x, 2);
  CHECK(fast.sample_rate_hz() == Approx(10.0));
  CHECK(fast.counters().implausible_rates == 1);
  CHECK(fast.spectra(SpectrumKind::kSensors)[0]->window_samples() == 40);
  fast.add_sensors(2, 2e-9, x, 2);
  CHECK(fast.counters().implausible_rates == 1);  // the rate is decided once
  // Too slow, and too many samples in all the channels' windows (128 + 128 channels at 5 kHz).
  RobotAnalysis slow(2, 1, settings());
  slow.add_sensors(0, 0.0, x, 2);
  slow.add_sensors(1, 1000.0, x, 2);
  CHECK(slow.counters().implausible_rates == 1);
  CHECK(slow.sample_rate_hz() == Approx(10.0));
  std::vector<double> wide(128, 0.0);
  RobotAnalysis big(128, 128, settings());
  big.add_sensors(0, 0.0, wide.data(), 128);
  big.add_sensors(1, 2e-4, wide.data(), 128);
  CHECK(big.counters().implausible_rates == 1);
  CHECK(big.sample_rate_hz() == Approx(10.0));
  // A 20-motor snake at 1 kHz, each frame a physics step: taken.
  std::vector<double> joints(20, 0.0);
  RobotAnalysis snake(20, 20, settings());
  snake.add_sensors(0, 0.0, joints.data(), 20);
  snake.add_sensors(1, 0.001, joints.data(), 20);
  CHECK(snake.counters().implausible_rates == 0);
  CHECK(snake.sample_rate_hz() == Approx(1000.0));
  // The smallest physics step, a frame each: 10 kHz, taken for a robot of few channels.
  RobotAnalysis fine(2, 1, settings());
  fine.add_sensors(0, 0.0, x, 2);
  fine.add_sensors(1, 1e-4, x, 2);
  CHECK(fine.counters().implausible_rates == 0);
  CHECK(fine.sample_rate_hz() == Approx(10000.0));
}

TEST_CASE("APeerAlternatingTwoRatesHasTheSpectraBuiltABoundedNumberOfTimes",
          "[monitor][analysis][hostile]") {
  const double x[2] = {0.1, 0.2};
  RobotAnalysis a(2, 1, settings());
  // Each cycle: a restart (seq back to 0), then a second frame giving 50 Hz or 100 Hz in turn.
  int cycles = 0;
  for (; cycles < 2 * RobotAnalysis::kMaxRateChanges + 4; ++cycles) {
    const double dt = cycles % 2 == 0 ? 0.02 : 0.01;
    a.add_sensors(1000, 100.0, x, 2);
    a.add_sensors(0, 0.0, x, 2);
    a.add_sensors(1, dt, x, 2);
  }
  CHECK(a.counters().plant_restarts == static_cast<std::uint64_t>(cycles));
  // Every cycle changed the rate until the bound; the rest were refused.
  CHECK(a.counters().implausible_rates ==
        static_cast<std::uint64_t>(cycles - RobotAnalysis::kMaxRateChanges));
  // A restart at the same rate builds nothing and refuses nothing: the spectra are cleared.
  RobotAnalysis same(2, 1, settings());
  for (int k = 0; k < 40; ++k) {
    same.add_sensors(1000, 100.0, x, 2);
    same.add_sensors(0, 0.0, x, 2);
    same.add_sensors(1, 0.02, x, 2);
  }
  CHECK(same.counters().implausible_rates == 0);
  CHECK(same.sample_rate_hz() == Approx(50.0));
  CHECK(same.spectra(SpectrumKind::kSensors)[0]->window_samples() == 200);
}

TEST_CASE("RepeatsAreIgnoredGapsCountedRestartsStartAgain", "[monitor][analysis]") {
  RobotAnalysis a(1, 1, settings());
  const double v[1] = {0.5};
  for (std::uint64_t k = 0; k < 10; ++k) a.add_sensors(k, 0.02 * k, v, 1);
  a.add_sensors(9, 0.18, v, 1);  // re-sent by a lockstep plant
  CHECK(a.counters().repeated_frames == 1);
  a.add_sensors(15, 0.30, v, 1);  // 10..14 lost
  CHECK(a.counters().missed_sensor_frames == 5);
  CHECK(a.counters().sensor_frames == 11);
  a.add_sensors(0, 0.0, v, 1);  // a new plant
  CHECK(a.counters().plant_restarts == 1);
  CHECK_FALSE(a.add_sensors(1, 0.02, v, 2));  // wrong size
  CHECK(a.counters().size_mismatches == 1);
  a.add_motors(3, v, 1);
  a.add_motors(3, v, 1);
  a.add_motors(2, v, 1);  // older than the newest: dropped
  a.add_motors(6, v, 1);
  CHECK(a.counters().motor_frames == 2);
  CHECK(a.counters().missed_motor_frames == 2);
}

TEST_CASE("ModelSamplesGiveDetAndSingularValues", "[monitor][analysis]") {
  RobotAnalysis a(2, 2, settings());
  const double A[4] = {0.5, 0.5, 0.5, 0.5};  // the projector p p^T (alpha = 1)
  REQUIRE(a.add_model(A, 2, 2));
  CHECK(a.model().det == Approx(0.0).margin(1e-12));
  CHECK(a.model().singular_values[0] == Approx(1.0));
  CHECK_FALSE(a.add_model(A, 2, 3));
  CHECK(a.counters().state_samples == 1);
}

TEST_CASE("LostFramesAreFilledSoTheSpectraKeepTheirTimeBase", "[monitor][analysis]") {
  // 400 frames at 50 Hz, with frames 150..169 lost: the gap is filled with the last value, so
  // the spectra come at the same frames and with the same times as without the loss.
  AnalysisSettings s;
  s.sensors = {2.0, 0.5};
  s.motors = {2.0, 0.5};
  RobotAnalysis full(1, 1, s), lossy(1, 1, s);
  std::vector<double> full_t, lossy_t;
  for (std::uint64_t k = 0; k < 400; ++k) {
    const double v[1] = {std::sin(0.3 * static_cast<double>(k))};
    const double t = 0.02 * static_cast<double>(k);
    if (full.add_sensors(k, t, v, 1))
      full_t.push_back(full.spectrum_time_s(SpectrumKind::kSensors));
    if (k >= 150 && k < 170) continue;
    if (lossy.add_sensors(k, t, v, 1)) {
      lossy_t.push_back(lossy.spectrum_time_s(SpectrumKind::kSensors));
    }
  }
  CHECK(lossy.counters().missed_sensor_frames == 20);
  // A gap may complete several windows at once (one spectrum is reported for them); the last
  // spectrum comes at the same frame as without the loss (unfilled, 20 frames later).
  REQUIRE(lossy_t.size() >= full_t.size() - 2);
  CHECK(lossy_t.back() == Approx(full_t.back()));
}
