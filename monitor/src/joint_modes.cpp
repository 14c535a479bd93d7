// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/joint_modes.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <fftw3.h>
#include <Eigen/Eigenvalues>

namespace hk::monitor {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kRoundOff = 1e-24;  // a total variance below this is a constant's round-off

double hann(std::size_t i, std::size_t n) {
  return n < 2 ? 1.0 : 0.5 - 0.5 * std::cos(kTwoPi * static_cast<double>(i) / (n - 1));
}

// The Hann-windowed Fourier coefficient of column `c` of x's rows [from, from + n) (their mean
// removed) at f cycles per frame.
std::complex<double> coefficient(const Eigen::MatrixXd& x, Eigen::Index c, Eigen::Index from,
                                 Eigen::Index n, double f) {
  const double mean = x.col(c).segment(from, n).mean();
  std::complex<double> sum = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = hann(static_cast<std::size_t>(i), static_cast<std::size_t>(n));
    sum += w * (x(from + i, c) - mean) * std::polar(1.0, -kTwoPi * f * static_cast<double>(i));
  }
  return sum;
}

double rms_of(const Eigen::MatrixXd& block) {
  const Eigen::MatrixXd centred = block.rowwise() - block.colwise().mean();
  return std::sqrt(centred.squaredNorm() / static_cast<double>(block.size()));
}

// The Hann-windowed periodogram of every column of `block` (its mean removed), summed over the
// columns: bins k = 0 .. N / 2, bin k at k / (N / rate) Hz.
std::vector<double> summed_spectrum(const Eigen::MatrixXd& block) {
  const auto n = static_cast<std::size_t>(block.rows());
  std::vector<double> power(n / 2 + 1, 0.0);
  double* in = fftw_alloc_real(n);
  fftw_complex* out = fftw_alloc_complex(n / 2 + 1);
  const fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), in, out, FFTW_ESTIMATE);
  for (Eigen::Index c = 0; c < block.cols(); ++c) {
    const double mean = block.col(c).mean();
    for (std::size_t i = 0; i < n; ++i) {
      in[i] = hann(i, n) * (block(static_cast<Eigen::Index>(i), c) - mean);
    }
    fftw_execute(plan);
    for (std::size_t k = 0; k < power.size(); ++k) {
      power[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
    }
  }
  fftw_destroy_plan(plan);
  fftw_free(in);
  fftw_free(out);
  return power;
}

struct Window {
  Eigen::Index from = 0;
  double rms = 0;
  double leading_share = 0;
  Eigen::MatrixXd leading;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

double JointMode::median_phase_locking() const { return median(phase_locking); }

std::vector<double> variance_shares(const Eigen::MatrixXd& x, Eigen::MatrixXd* leading) {
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::MatrixXd covariance =
      centred.transpose() * centred / std::max<double>(1.0, static_cast<double>(x.rows()));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
  const Eigen::Index n = covariance.rows();
  std::vector<double> shares(static_cast<std::size_t>(n), 0.0);
  const double total = covariance.trace();
  for (Eigen::Index i = 0; i < n; ++i) {
    // Eigen's eigenvalues ascend.
    shares[static_cast<std::size_t>(i)] =
        total > kRoundOff ? std::max(0.0, solver.eigenvalues()(n - 1 - i)) / total : 0.0;
  }
  if (leading != nullptr) {
    leading->resize(n, 2);
    leading->col(0) = solver.eigenvectors().col(n - 1);
    leading->col(1) = solver.eigenvectors().col(n - 2);
  }
  return shares;
}

double subspace_overlap(const Eigen::MatrixXd& u, const Eigen::MatrixXd& v) {
  return (u.transpose() * v).squaredNorm() / static_cast<double>(u.cols());
}

BandPeak band_peak(const Eigen::MatrixXd& block, double rate_hz, double min_hz, double max_hz,
                   double peak_half_width_hz) {
  BandPeak peak;
  if (block.rows() < 4 || !(rate_hz > 0)) return peak;
  const std::vector<double> power = summed_spectrum(block);
  const double bin_hz = rate_hz / static_cast<double>(block.rows());
  double band = 0, total = 0, best = -1;
  for (std::size_t k = 1; k < power.size(); ++k) {
    total += power[k];
    const double hz = static_cast<double>(k) * bin_hz;
    if (hz < min_hz || hz > max_hz) continue;
    band += power[k];
    if (power[k] > best) {
      best = power[k];
      peak.hz = hz;
    }
  }
  peak.band_share = total > kRoundOff ? band / total : 0.0;
  if (peak.hz > 0 && total > kRoundOff) {
    double near = 0;
    for (std::size_t k = 1; k < power.size(); ++k) {
      if (std::abs(static_cast<double>(k) * bin_hz - peak.hz) <= peak_half_width_hz)
        near += power[k];
    }
    peak.peak_share = near / total;
  }
  return peak;
}

std::vector<JointMode> joint_modes(const std::vector<double>& t, const Eigen::MatrixXd& x,
                                   const JointModeOptions& o) {
  if (static_cast<std::size_t>(x.rows()) != t.size() || x.cols() < 2 || o.stride < 1 ||
      o.stride >= x.cols()) {
    throw std::invalid_argument(
        "joint_modes: x needs t.size() rows and at least 2 joints, the stride 1 to joints - 1");
  }
  std::vector<JointMode> modes;
  if (t.size() < 4) return modes;
  const double rate_hz = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  const auto frames = [&](double s) { return static_cast<Eigen::Index>(std::lround(s * rate_hz)); };
  const Eigen::Index window = frames(o.window_s), hop = std::max<Eigen::Index>(1, frames(o.hop_s));
  std::vector<Window> windows;
  for (Eigen::Index from = 0; window >= 4 && from + window <= x.rows(); from += hop) {
    Window w;
    w.from = from;
    const Eigen::MatrixXd block = x.middleRows(from, window);
    w.rms = rms_of(block);
    const auto shares = variance_shares(block, &w.leading);
    w.leading_share = shares[0] + shares[1];
    windows.push_back(std::move(w));
  }
  for (std::size_t i = 0; i < windows.size();) {
    if (windows[i].rms < o.min_rms) {
      ++i;
      continue;
    }
    std::size_t last = i;
    while (last + 1 < windows.size() && windows[last + 1].rms >= o.min_rms &&
           subspace_overlap(windows[i].leading, windows[last + 1].leading) >= o.min_overlap) {
      ++last;
    }
    const Eigen::Index from = windows[i].from;
    const Eigen::Index rows = windows[last].from + window - from;
    JointMode mode;
    mode.start_s = t[static_cast<std::size_t>(from)];
    mode.end_s = t[static_cast<std::size_t>(from + rows - 1)];
    const Eigen::MatrixXd span = x.middleRows(from, rows);
    Eigen::MatrixXd leading;
    mode.variance_shares = variance_shares(span, &leading);
    std::vector<double> window_shares;
    for (std::size_t w = i; w <= last; ++w) window_shares.push_back(windows[w].leading_share);
    mode.window_leading_share = median(window_shares);
    // The same windows of the joints each moved on their own: joint k shifted in time by k / n
    // of the span (circularly), its spectrum and amplitude kept, the joints' coupling gone.
    Eigen::MatrixXd shifted(rows, x.cols());
    for (Eigen::Index k = 0; k < x.cols(); ++k) {
      const Eigen::Index by = rows * k / x.cols();
      shifted.col(k).head(rows - by) = span.col(k).tail(rows - by);
      shifted.col(k).tail(by) = span.col(k).head(by);
    }
    std::vector<double> independent_shares;
    for (std::size_t w = i; w <= last; ++w) {
      const auto shares = variance_shares(shifted.middleRows(windows[w].from - from, window));
      independent_shares.push_back(shares[0] + shares[1]);
    }
    mode.independent_leading_share = median(independent_shares);
    const BandPeak peak = band_peak(span, rate_hz, o.min_hz, o.max_hz, o.peak_half_width_hz);
    mode.dominant_hz = peak.hz;
    mode.band_share = peak.band_share;
    mode.peak_share = peak.peak_share;
    const Eigen::Index sub = frames(o.phase_window_s);
    const Eigen::Index sub_hop = std::max<Eigen::Index>(1, sub / 2);
    const double f = mode.dominant_hz / rate_hz;
    for (Eigen::Index k = 0; k + o.stride < x.cols(); ++k) {
      std::complex<double> sum = 0;
      int count = 0;
      for (Eigen::Index s = 0; f > 0 && sub >= 4 && s + sub <= rows; s += sub_hop) {
        const std::complex<double> z = coefficient(x, k, from + s, sub, f) *
                                       std::conj(coefficient(x, k + o.stride, from + s, sub, f));
        if (std::abs(z) > 0) sum += z / std::abs(z);
        ++count;
      }
      mode.phase_locking.push_back(count > 0 ? std::abs(sum) / count : 0.0);
      mode.phase_lag_rad.push_back(count > 0 ? std::arg(sum) : 0.0);
    }
    modes.push_back(std::move(mode));
    i = last + 1;
  }
  return modes;
}

}  // namespace hk::monitor
