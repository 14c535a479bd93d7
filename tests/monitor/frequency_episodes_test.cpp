// SPDX-License-Identifier: Apache-2.0
// Decaying frequency jumps (frequency_episodes.hpp): a jump that decays gradually, one that drops
// at once, a chirp, and white noise through the monitor's own STFT.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "hk/monitor/frequency_episodes.hpp"
#include "hk/monitor/short_time_fourier.hpp"

using namespace hk::monitor;

namespace {

// 0.5 s hops: `seconds` at `hz`, or a ramp from `hz` to `to_hz`.
void add(std::vector<double>& t, std::vector<double>& f, double seconds, double hz, double to_hz) {
  const int n = static_cast<int>(seconds * 2);
  for (int i = 0; i < n; ++i) {
    t.push_back(t.empty() ? 0.0 : t.back() + 0.5);
    f.push_back(hz + (to_hz - hz) * i / n);
  }
}

}  // namespace

TEST_CASE("AJumpThatDecaysGraduallyIsAnEpisode", "[monitor][signatures]") {
  std::vector<double> t, f;
  add(t, f, 90, 0.5, 0.5);
  add(t, f, 2, 0.5, 3.0);   // a jump within 2 s
  add(t, f, 25, 3.0, 0.5);  // decaying over 25 s
  add(t, f, 60, 0.5, 0.5);
  add(t, f, 2, 0.5, 3.0);  // a jump that drops back within 3 s
  add(t, f, 3, 3.0, 0.5);
  add(t, f, 60, 0.5, 0.5);
  add(t, f, 30, 0.5, 3.0);  // a slow rise (a chirp) is no jump
  add(t, f, 2, 3.0, 0.5);
  add(t, f, 60, 0.5, 0.5);
  add(t, f, 2, 0.5, 2.5);  // a plateau that drops at once to one bin above the baseline
  add(t, f, 10, 2.5, 2.5);
  add(t, f, 12, 1.0, 1.0);
  add(t, f, 60, 0.5, 0.5);
  std::vector<DominantPeak> peaks;
  for (double hz : f) peaks.push_back({hz, 0.5});
  const auto e = decaying_jumps(t, peaks, FrequencyEpisodeOptions{});
  REQUIRE(e.size() == 1);
  CHECK(e[0].start_s == Approx(90).margin(3));
  CHECK(e[0].peak_hz == Approx(3.0).margin(0.3));
  CHECK(e[0].end_s - e[0].peak_s >= 10);
  std::vector<double> error(t.size(), 1.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 92 && t[i] < 110) error[i] = 2.0;
  }
  CHECK(inside_over_outside(t, error, e, 30) > 1.5);
}

TEST_CASE("WhiteNoiseHasNoDecayingJumps", "[monitor][signatures]") {
  // 10 minutes of white motor noise at 50 Hz through the monitor's STFT (2 s windows, 0.5 s hop,
  // the bins up to 10 Hz): its dominant frequency jumps about at random, but never rises and
  // decays as a mode does.
  const int seed = GENERATE(1, 2, 3);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.3);
  ShortTimeFourier stft(50, 2, 0.5);
  std::vector<double> t, bins;
  std::vector<DominantPeak> peaks;
  // The bins the spectrogram file holds: up to 10 Hz (the monitor's --max-hz).
  for (std::size_t k = 0; k < stft.power().size() && stft.bin_hz(k) <= 10.0; ++k) {
    bins.push_back(stft.bin_hz(k));
  }
  for (int i = 0; i < 50 * 600; ++i) {
    if (stft.push(noise(rng))) {
      t.push_back(i / 50.0);
      peaks.push_back(dominant_peak(bins.data(), stft.power().data(), bins.size()));
    }
  }
  CHECK(decaying_jumps(t, peaks, FrequencyEpisodeOptions{}).empty());
}

TEST_CASE("TheDominantPeakLiesAboveDC", "[monitor][signatures]") {
  // A drift or offset puts most power in the DC bin: the dominant frequency is the strongest bin
  // above it, its share of the power above DC. (Counting DC would make any offset a 0 Hz mode.)
  const double f[5] = {0.0, 0.5, 1.0, 1.5, 2.0};
  const double power[5] = {100.0, 1.0, 6.0, 2.0, 1.0};
  const DominantPeak p = dominant_peak(f, power, 5);
  CHECK(p.hz == 1.0);
  CHECK(p.share == Approx(0.6));
  const double flat[5] = {100.0, 0.0, 0.0, 0.0, 0.0};
  CHECK(dominant_peak(f, flat, 5).share == 0.0);
}
