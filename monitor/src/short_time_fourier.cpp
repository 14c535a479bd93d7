// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/short_time_fourier.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hk::monitor {
namespace {

constexpr double kTwoPi = 6.283185307179586;

}  // namespace

ShortTimeFourier::ShortTimeFourier(double sample_rate_hz, double window_s, double hop_s)
    : rate_(sample_rate_hz) {
  if (!(sample_rate_hz > 0) || !(window_s > 0) || !(hop_s > 0) || hop_s > window_s) {
    throw std::invalid_argument(
        "STFT needs rate > 0 and 0 < hop <= window (got rate " + std::to_string(sample_rate_hz) +
        " Hz, window " + std::to_string(window_s) + " s, hop " + std::to_string(hop_s) + " s)");
  }
  window_ = static_cast<std::size_t>(std::lround(window_s * sample_rate_hz));
  hop_ = static_cast<std::size_t>(std::max(1L, std::lround(hop_s * sample_rate_hz)));
  if (window_ < 2) throw std::invalid_argument("STFT window shorter than two samples");
  ring_.assign(window_, 0.0);
  hann_.resize(window_);
  for (std::size_t i = 0; i < window_; ++i) {
    hann_[i] = 0.5 - 0.5 * std::cos(kTwoPi * static_cast<double>(i) / static_cast<double>(window_));
    hann_energy_ += hann_[i] * hann_[i];
  }
  in_ = fftw_alloc_real(window_);
  out_ = fftw_alloc_complex(window_ / 2 + 1);
  plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(window_), in_, out_, FFTW_ESTIMATE);
  power_.assign(window_ / 2 + 1, 0.0);
}

ShortTimeFourier::~ShortTimeFourier() {
  fftw_destroy_plan(plan_);
  fftw_free(in_);
  fftw_free(out_);
}

void ShortTimeFourier::clear() {
  std::fill(ring_.begin(), ring_.end(), 0.0);
  std::fill(power_.begin(), power_.end(), 0.0);
  next_ = 0;
  count_ = 0;
  dominant_hz_ = 0.0;
  dominant_power_ = 0.0;
}

bool ShortTimeFourier::push(double sample) {
  ring_[next_] = sample;
  next_ = (next_ + 1) % window_;
  ++count_;
  if (count_ < window_ || (count_ - window_) % hop_ != 0) return false;
  double mean = 0.0;
  for (double v : ring_) mean += v;
  mean /= static_cast<double>(window_);
  for (std::size_t i = 0; i < window_; ++i) {  // oldest sample first
    in_[i] = (ring_[(next_ + i) % window_] - mean) * hann_[i];
  }
  fftw_execute(plan_);
  dominant_power_ = -1.0;
  for (std::size_t k = 0; k < power_.size(); ++k) {
    power_[k] = (out_[k][0] * out_[k][0] + out_[k][1] * out_[k][1]) / hann_energy_;
    if (k >= 1 && power_[k] > dominant_power_) {
      dominant_power_ = power_[k];
      dominant_hz_ = bin_hz(k);
    }
  }
  return true;
}

}  // namespace hk::monitor
