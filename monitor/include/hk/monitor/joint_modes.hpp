// SPDX-License-Identifier: Apache-2.0
#pragma once
// Collective modes of a chain's joint angles (issue 16; the paper's Sec. 5: "collective modes are
// excited by this bootstrapping phenomenon" in the snakes). From the joint angles x(t) (frames by
// joints, rad / 1.0: the snake's sensors, snake_robot.hpp):
//   window    `window_s` of frames every `hop_s`: the covariance S of x over it, its eigenvalues
//             l_1 >= ... >= l_n (the principal components' variances) and the leading 2-D
//             principal subspace U (the eigenvectors of l_1, l_2); rms = sqrt(trace S / n).
//   held mode consecutive windows, each active (rms >= min_rms) and each with its U close to the
//             mode's FIRST window's U0 (not the previous window's: a drifting mode ends):
//             overlap(U, U0) = ||U0^T U||_F^2 / 2 (the mean squared cosine of the principal
//             angles; 1 the same plane, 2/n on average for random planes) >= min_overlap.
//   in a mode variance_shares: l_i / sum l over the mode's whole span (the PCA spectrum);
//             window_leading_share: the median over its windows of (l_1 + l_2) / sum l;
//             independent_leading_share: the same for the joints each shifted in time by k / n
//             of the mode's span (circularly): each joint's spectrum and amplitude kept, their
//             coupling gone (slow joints give few independent samples in 10 s, so this is about
//             0.5 rather than 2 / n);
//             the joints' spectrum: their Hann-windowed periodograms over the span (each joint's
//             mean removed), summed; dominant_hz: its peak between min_hz and max_hz (DC never
//             counts); band_share: its power between min_hz and max_hz over all its power above
//             DC (a held posture that drifts slowly has little there: it is no oscillation);
//             peak_share: its power within peak_half_width_hz of dominant_hz over all its power
//             above DC (how much of the joints' motion the mode's oscillation itself carries);
//             phase locking of neighbours k, k + stride (the same axis of neighbouring joints:
//             stride = axes per joint) at that frequency: over sub-windows of
//             phase_window_s (hop half of it), z = X_k conj(X_k+1) with X the Hann-windowed
//             Fourier coefficient of the joint axis at dominant_hz; locking = |mean of z / |z||
//             (1: the same lag in every sub-window, a wave or a standing pattern; about
//             1 / sqrt(sub-windows) for independent joints); lag = arg of that mean (rad, > 0:
//             joint k leads).
// Preconditions: t strictly increasing at a constant rate (the monitor's records fill lost
// frames), x with t.size() rows and at least 2 columns. Allocates: an analysis of records.

#include <vector>

#include <Eigen/Core>

namespace hk::monitor {

struct JointModeOptions {
  double window_s = 10.0;
  double hop_s = 5.0;
  double min_rms = 0.1;
  double min_overlap = 0.5;
  double phase_window_s = 5.0;
  int stride = 1;  // axes per joint
  double min_hz = 0.4;
  double max_hz = 5.0;
  double peak_half_width_hz = 0.15;
};

struct JointMode {
  double start_s = 0, end_s = 0;
  std::vector<double> variance_shares;  // descending, sum 1
  double window_leading_share = 0;
  double independent_leading_share = 0;
  double dominant_hz = 0;
  double band_share = 0;
  double peak_share = 0;
  std::vector<double> phase_locking;  // per neighbour pair (k, k + stride)
  std::vector<double> phase_lag_rad;  // per neighbour pair
  double duration_s() const { return end_s - start_s; }
  double median_phase_locking() const;
};

// The covariance's eigenvalues over the rows of x, descending, as shares of their sum (all 0 for
// a constant x: total variance below 1e-24); `leading` (when given) gets the eigenvectors of the
// first two, n by 2.
std::vector<double> variance_shares(const Eigen::MatrixXd& x, Eigen::MatrixXd* leading = nullptr);

// ||u^T v||_F^2 / cols: 1 for the same subspace, 0 for orthogonal ones (u, v orthonormal columns).
double subspace_overlap(const Eigen::MatrixXd& u, const Eigen::MatrixXd& v);

// The joints' spectrum over the rows of `block` (its columns' Hann-windowed periodograms, each
// column's mean removed, summed; bins k / (rows / rate), k >= 1: DC never counts): hz, its largest
// bin within [min_hz, max_hz] (0 when none lies there); band_share, the power in that band over
// all the power above DC; peak_share, the power within peak_half_width_hz of hz over all the power
// above DC (0 when there is no peak).
struct BandPeak {
  double hz = 0;
  double band_share = 0;
  double peak_share = 0;
};
BandPeak band_peak(const Eigen::MatrixXd& block, double rate_hz, double min_hz, double max_hz,
                   double peak_half_width_hz = 0.15);

// The held modes of x, in time order.
std::vector<JointMode> joint_modes(const std::vector<double>& t, const Eigen::MatrixXd& x,
                                   const JointModeOptions& options = {});

}  // namespace hk::monitor
