// SPDX-License-Identifier: Apache-2.0
#pragma once
// Short-time Fourier transform of one channel, as in the paper's spectrograms (Fig. 2: motor
// values, 2 s windows, 0.5 s hop; Fig. 4: IR sensors, 10 s windows). Samples arrive one at a
// time at a fixed rate; every hop the last `window` samples, with their mean removed and a Hann
// window applied, go through a real FFT (FFTW, plan made once). Power spectrum:
//   P_k = |X_k|^2 / sum(w^2),  f_k = k * rate / N,  k = 0 .. N/2   (N = window samples)
// The dominant frequency is the f_k of the largest P_k for k >= 1 (the mean is removed, so the
// DC bin carries no information). push() allocates nothing.

#include <fftw3.h>

#include <cstddef>
#include <vector>

namespace hk::monitor {

class ShortTimeFourier {
 public:
  // Throws std::invalid_argument unless rate > 0, window >= 2 samples and 0 < hop <= window.
  ShortTimeFourier(double sample_rate_hz, double window_s, double hop_s);
  ~ShortTimeFourier();
  ShortTimeFourier(const ShortTimeFourier&) = delete;
  ShortTimeFourier& operator=(const ShortTimeFourier&) = delete;

  // Adds one sample; returns true when a new spectrum is ready (a full window, every hop).
  bool push(double sample);
  // Back to no samples seen (the window's buffers kept): a restarted series.
  void clear();

  const std::vector<double>& power() const { return power_; }  // N/2 + 1 bins
  double bin_hz(std::size_t k) const { return static_cast<double>(k) * rate_ / window_; }
  double dominant_hz() const { return dominant_hz_; }
  double dominant_power() const { return dominant_power_; }
  std::size_t window_samples() const { return window_; }
  std::size_t hop_samples() const { return hop_; }

 private:
  double rate_;
  std::size_t window_;
  std::size_t hop_;
  std::vector<double> ring_;  // the last `window_` samples
  std::size_t next_ = 0;      // where the next sample goes
  std::size_t count_ = 0;     // samples seen
  std::vector<double> hann_;
  double hann_energy_ = 0.0;
  double* in_;
  fftw_complex* out_;
  fftw_plan plan_;
  std::vector<double> power_;
  double dominant_hz_ = 0.0;
  double dominant_power_ = 0.0;
};

}  // namespace hk::monitor
