// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "hk/monitor/joint_modes.hpp"

using namespace hk::monitor;

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kRate_hz = 50.0;
constexpr int kJoints = 10;

std::vector<double> times(double seconds) {
  std::vector<double> t(static_cast<std::size_t>(seconds * kRate_hz));
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / kRate_hz;
  return t;
}

// Joint k at amplitude(k, t) sin(2 pi f t - k lag), plus independent noise of `noise` rms.
template <typename Amplitude>
Eigen::MatrixXd wave(const std::vector<double>& t, double f, double lag, Amplitude amplitude,
                     double noise, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(t.size()), kJoints);
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (int k = 0; k < kJoints; ++k) {
      x(static_cast<Eigen::Index>(i), k) =
          amplitude(k, t[i]) * std::sin(kTwoPi * f * t[i] - k * lag) + noise * n(rng);
    }
  }
  return x;
}

// Joint k at 0.4 sin(phi_k(t) - k lag): the phase wanders (a random walk about 1.1 Hz, 1.5 rad
// per sqrt(s)); `common`: one walk for every joint (a wave whose pace drifts), else one walk per
// joint (each joint oscillating on its own, with the same spectrum).
Eigen::MatrixXd wandering_wave(const std::vector<double>& t, double lag, bool common,
                               unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(t.size()), kJoints);
  std::vector<double> phase(kJoints, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double step = kTwoPi * 1.1 / kRate_hz;
    const double shared = 1.5 * std::sqrt(1.0 / kRate_hz) * n(rng);
    for (int k = 0; k < kJoints; ++k) {
      phase[static_cast<std::size_t>(k)] +=
          step + (common ? shared : 1.5 * std::sqrt(1.0 / kRate_hz) * n(rng));
      x(static_cast<Eigen::Index>(i), k) =
          0.4 * std::sin(phase[static_cast<std::size_t>(k)] - k * lag);
    }
  }
  return x;
}

Eigen::MatrixXd noise(const std::vector<double>& t, double rms, unsigned seed) {
  return wave(
      t, 1.0, 0.0, [](int, double) { return 0.0; }, rms, seed);
}

double longest(const std::vector<JointMode>& modes) {
  double best = 0;
  for (const auto& m : modes) best = std::max(best, m.duration_s());
  return best;
}

}  // namespace

TEST_CASE("VarianceSharesSeparateACollectiveMotionFromIndependentJoints", "[monitor][snake]") {
  const auto t = times(20);
  // A travelling wave is two components (sin and cos of the phase): the first two carry it all.
  const auto shares = variance_shares(wave(
      t, 1.0, 0.6, [](int, double) { return 0.5; }, 0.01));
  REQUIRE(shares.size() == kJoints);
  CHECK(shares[0] + shares[1] > 0.99);
  CHECK(shares[0] >= shares[1]);
  // Independent joints: each component about 1 / n (sampling spreads them a little).
  const auto flat = variance_shares(noise(t, 0.3, 3));
  CHECK(flat[0] + flat[1] < 0.35);
  double sum = 0;
  for (double s : flat) sum += s;
  CHECK(sum == Approx(1.0));
  CHECK(variance_shares(Eigen::MatrixXd::Constant(100, 4, 0.2)) == std::vector<double>(4, 0.0));
}

TEST_CASE("SubspaceOverlapIsOneForThePlaneAndZeroAcrossIt", "[monitor][snake]") {
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(4, 2), v = Eigen::MatrixXd::Zero(4, 2);
  u(0, 0) = u(1, 1) = 1;
  v(0, 1) = 1;
  v(1, 0) = -1;  // the same plane, other basis
  CHECK(subspace_overlap(u, v) == Approx(1.0));
  v.setZero();
  v(2, 0) = v(3, 1) = 1;
  CHECK(subspace_overlap(u, v) == Approx(0.0).margin(1e-12));
  v.setZero();
  v(0, 0) = v(2, 1) = 1;  // shares one axis
  CHECK(subspace_overlap(u, v) == Approx(0.5));
}

TEST_CASE("TheBandPeakIgnoresDCAndTheBandsEdges", "[monitor][snake]") {
  const auto t = times(30);
  Eigen::MatrixXd s(static_cast<Eigen::Index>(t.size()), 2);
  for (std::size_t i = 0; i < t.size(); ++i) {
    s(static_cast<Eigen::Index>(i), 0) = 5.0 + 0.1 * std::sin(kTwoPi * 0.8 * t[i]);
    s(static_cast<Eigen::Index>(i), 1) = -3.0 + 0.1 * std::cos(kTwoPi * 0.8 * t[i]);
  }
  BandPeak peak = band_peak(s, kRate_hz, 0.4, 5.0);
  CHECK(peak.hz == Approx(0.8).margin(1.0 / 30));
  CHECK(peak.band_share > 0.95);
  // A slow drift (0.1 Hz) below the band and a weaker 2 Hz line in it: the 2 Hz line, with a
  // small share of the power.
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double v = std::sin(kTwoPi * 0.1 * t[i]) + 0.05 * std::sin(kTwoPi * 2.0 * t[i]);
    s(static_cast<Eigen::Index>(i), 0) = s(static_cast<Eigen::Index>(i), 1) = v;
  }
  peak = band_peak(s, kRate_hz, 0.4, 5.0);
  CHECK(peak.hz == Approx(2.0).margin(1.0 / 30));
  CHECK(peak.band_share < 0.05);
  CHECK(band_peak(Eigen::MatrixXd::Ones(3, 2), kRate_hz, 0.4, 5.0).hz == 0.0);
}

// How much of the joints' power the peak itself carries: a pure line nearly all of it; beside a
// slow posture drift, the line's part of the power; beside white noise as strong, about half.
TEST_CASE("ThePeakShareIsThePowerNearTheDominantFrequency", "[monitor][snake]") {
  const auto t = times(60);
  const Eigen::MatrixXd x = wave(
      t, 1.0, 0.5, [](int, double) { return 0.3; }, 0.0);
  BandPeak peak = band_peak(x, kRate_hz, 0.4, 5.0);
  CHECK(peak.hz == Approx(1.0).margin(1.0 / 60));
  CHECK(peak.peak_share > 0.98);
  CHECK(band_peak(x, kRate_hz, 0.4, 5.0, 0.0).peak_share < 0.9);  // the Hann main lobe's bins
  // The same line and a 0.1 Hz drift of half its amplitude: a fifth of the power is posture.
  Eigen::MatrixXd drift = x;
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (int k = 0; k < kJoints; ++k) {
      drift(static_cast<Eigen::Index>(i), k) += 0.15 * std::sin(kTwoPi * 0.1 * t[i] + k);
    }
  }
  peak = band_peak(drift, kRate_hz, 0.4, 5.0);
  CHECK(peak.hz == Approx(1.0).margin(1.0 / 60));
  CHECK(peak.peak_share == Approx(0.8).margin(0.03));
  // The line under white noise of the same power: the noise spreads over 25 Hz, 0.3 Hz of it
  // near the peak.
  peak = band_peak(x + noise(t, 0.3 / std::sqrt(2.0), 5), kRate_hz, 0.4, 5.0);
  CHECK(peak.peak_share == Approx(0.5 + 0.5 * 0.3 / 25).margin(0.04));
  CHECK(band_peak(Eigen::MatrixXd::Ones(100, 2), kRate_hz, 0.4, 5.0).peak_share == 0.0);
  const auto modes = joint_modes(t, drift);
  REQUIRE(modes.size() == 1);
  CHECK(modes[0].peak_share == Approx(0.8).margin(0.03));
}

TEST_CASE("ATravellingWaveIsOneHeldModeWithItsLagLocked", "[monitor][snake]") {
  const auto t = times(60);
  const auto x = wave(
      t, 1.2, 0.7, [](int, double) { return 0.4; }, 0.03);
  const auto modes = joint_modes(t, x);
  REQUIRE(modes.size() == 1);
  const JointMode& m = modes[0];
  CHECK(m.duration_s() > 59);
  CHECK(m.window_leading_share > 0.95);
  CHECK(m.variance_shares[0] + m.variance_shares[1] > 0.95);
  CHECK(m.dominant_hz == Approx(1.2).margin(1.0 / 60));
  CHECK(m.band_share > 0.95);
  REQUIRE(m.phase_locking.size() == kJoints - 1);
  CHECK(m.median_phase_locking() > 0.95);
  for (double lag : m.phase_lag_rad) CHECK(lag == Approx(0.7).margin(0.1));  // joint k leads
}

TEST_CASE("AWaveIsCarriedByFewerComponentsThanItsJointsOnTheirOwn", "[monitor][snake]") {
  // Time shifts keep each joint's spectrum and break the joints' coupling: a wave whose pace
  // wanders (one phase for all) then spreads over many components; joints that wander each on
  // their own are as spread as their shifted copies.
  const auto t = times(120);
  JointModeOptions any_plane;
  any_plane.min_overlap = 0;
  const auto coupled = joint_modes(t, wandering_wave(t, 0.7, true), any_plane);
  REQUIRE(coupled.size() == 1);
  CHECK(coupled[0].window_leading_share > 0.95);
  CHECK(coupled[0].window_leading_share - coupled[0].independent_leading_share > 0.3);
  CHECK(coupled[0].median_phase_locking() > 0.9);
  CHECK(coupled[0].band_share > 0.9);
  const auto alone = joint_modes(t, wandering_wave(t, 0.7, false), any_plane);
  REQUIRE(alone.size() == 1);
  CHECK(std::abs(alone[0].window_leading_share - alone[0].independent_leading_share) < 0.08);
  CHECK(alone[0].median_phase_locking() < 0.5);
}

TEST_CASE("ASlowlyDriftingPostureIsNoOscillation", "[monitor][snake]") {
  // A slow wave, once in 20 s: a held pattern, but hardly any of its power lies between 0.4 and
  // 5 Hz.
  const auto t = times(100);
  const auto modes = joint_modes(t, wave(
                                        t, 0.05, 0.3, [](int, double) { return 0.4; }, 0.01));
  REQUIRE_FALSE(modes.empty());
  CHECK(longest(modes) > 30);
  for (const auto& m : modes) CHECK(m.band_share < 0.25);
  // The same pattern at 1 Hz has its power there.
  const auto fast = joint_modes(t, wave(
                                       t, 1.0, 0.3, [](int, double) { return 0.4; }, 0.01));
  REQUIRE(fast.size() == 1);
  CHECK(fast[0].band_share > 0.9);
}

TEST_CASE("IndependentJointsHoldNoModeAndLockNoLag", "[monitor][snake]") {
  // As active as the wave, but every joint on its own: the leading plane changes from window to
  // window, so no mode lasts beyond a window or two, and no lag is kept.
  const auto t = times(120);
  const auto modes = joint_modes(t, noise(t, 0.3, 11));
  CHECK(longest(modes) < 30);
  // Held together by force (any plane overlaps enough): no lag is locked over the 120 s (47
  // sub-windows: about 1 / sqrt(47) by chance), and two components carry little.
  JointModeOptions any_plane;
  any_plane.min_overlap = 0;
  const auto forced = joint_modes(t, noise(t, 0.3, 11), any_plane);
  REQUIRE(forced.size() == 1);
  CHECK(forced[0].duration_s() > 119);
  CHECK(forced[0].median_phase_locking() < 0.3);
  CHECK(forced[0].window_leading_share < 0.4);
}

TEST_CASE("AModeThatDriftsEndsWhereItLeftItsFirstWindow", "[monitor][snake]") {
  // A standing pattern whose bump of amplitude moves from the head to the tail over 120 s: each
  // window is close to the one before, but not to the first. Compared with the previous window
  // (a bug) it would be one mode of 120 s.
  const auto t = times(120);
  const auto bump = [](int k, double time) {
    const double centre = (kJoints - 1) * time / 120.0;
    return 0.5 * std::exp(-0.5 * (k - centre) * (k - centre) / 1.5);
  };
  const auto modes = joint_modes(t, wave(t, 1.0, 0.0, bump, 0.01));
  REQUIRE(modes.size() >= 2);
  CHECK(longest(modes) < 90);
}

TEST_CASE("QuietJointsAndAStandingPattern", "[monitor][snake]") {
  const auto t = times(60);
  // Below 0.1 rad RMS: no mode.
  CHECK(joint_modes(t, wave(
                           t, 1.0, 0.5, [](int, double) { return 0.05; }, 0.01))
            .empty());
  // Neighbours in antiphase (a standing wave): one mode, lag pi, locked.
  const auto modes = joint_modes(t, wave(
                                        t, 0.8, kTwoPi / 2, [](int, double) { return 0.4; }, 0.03));
  REQUIRE(modes.size() == 1);
  CHECK(modes[0].median_phase_locking() > 0.95);
  for (double lag : modes[0].phase_lag_rad) CHECK(std::abs(lag) == Approx(kTwoPi / 2).margin(0.1));
  CHECK_THROWS_AS(joint_modes(t, Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(t.size()), 1)),
                  std::invalid_argument);
}
