// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>

#include "hk/monitor/short_time_fourier.hpp"

using hk::monitor::ShortTimeFourier;

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

TEST_CASE("PureSinePeaksInItsBin", "[monitor][stft]") {
  // 50 Hz sampling, 2 s windows (100 samples, 0.5 Hz bins), 0.5 s hop, as in the paper's Fig. 2.
  const double f = GENERATE(1.0, 3.5, 7.0, 12.5);
  ShortTimeFourier stft(50.0, 2.0, 0.5);
  CHECK(stft.window_samples() == 100);
  CHECK(stft.hop_samples() == 25);
  int spectra = 0;
  for (int i = 0; i < 500; ++i) {
    if (stft.push(0.3 + 0.8 * std::sin(kTwoPi * f * i / 50.0))) {
      ++spectra;
      REQUIRE(stft.dominant_hz() == Approx(f));
    }
  }
  CHECK(spectra == (500 - 100) / 25 + 1);
  // Parseval-like check: the peak bin holds most of the windowed sine's power.
  double total = 0;
  for (double p : stft.power()) total += p;
  CHECK(stft.dominant_power() > 0.3 * total);
}

TEST_CASE("ChirpHasARisingDominantFrequency", "[monitor][stft]") {
  // f(t) = 1 + 0.5 t Hz over 20 s: phase 2 pi (t + 0.25 t^2).
  ShortTimeFourier stft(50.0, 2.0, 0.5);
  double previous = 0;
  int rising = 0, windows = 0;
  double first = -1, last = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = i / 50.0;
    if (stft.push(std::sin(kTwoPi * (t + 0.25 * t * t)))) {
      ++windows;
      if (first < 0) first = stft.dominant_hz();
      if (stft.dominant_hz() >= previous) ++rising;
      previous = last = stft.dominant_hz();
      // The window centre's instantaneous frequency, to within a bin.
      const double centre = t - 1.0;
      REQUIRE(stft.dominant_hz() == Approx(1 + 0.5 * centre).margin(0.5));
    }
  }
  CHECK(rising == windows);
  CHECK(first < 2.0);
  CHECK(last > 9.5);
}

TEST_CASE("StftArgumentsAreValidated", "[monitor][stft]") {
  CHECK_THROWS_WITH(ShortTimeFourier(0.0, 2.0, 0.5), Catch::Contains("rate > 0"));
  CHECK_THROWS(ShortTimeFourier(50.0, 1.0, 2.0));
  CHECK_THROWS_WITH(ShortTimeFourier(50.0, 0.01, 0.01), Catch::Contains("two samples"));
}

TEST_CASE("TheHannWindowKeepsLeakageAwayFromThePeak", "[monitor][stft]") {
  // A sine half-way between two bins (10.25 Hz: bin 20.5 of 0.5 Hz bins) leaks into the bins
  // around it. Through the Hann window the power 10 bins away is below 1e-4 of the peak; a
  // rectangular window leaves about 1e-3 there.
  ShortTimeFourier stft(50.0, 2.0, 0.5);
  bool ready = false;
  for (int i = 0; i < 100; ++i) ready = stft.push(std::sin(kTwoPi * 10.25 * i / 50.0));
  REQUIRE(ready);
  const auto& p = stft.power();
  const double peak = std::max(p[20], p[21]);
  INFO("bins 10 and 31: " << p[10] / peak << ", " << p[31] / peak);
  CHECK(p[10] < 1e-4 * peak);
  CHECK(p[31] < 1e-4 * peak);
}
