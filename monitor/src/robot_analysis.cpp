// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/robot_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hk::monitor {

RobotAnalysis::RobotAnalysis(int sensors, int motors, const AnalysisSettings& settings)
    : n_(sensors),
      m_(motors),
      settings_(settings),
      rate_hz_(settings.fallback_sample_rate_hz),
      last_x_(static_cast<std::size_t>(std::max(sensors, 0)), 0.0),
      last_y_(static_cast<std::size_t>(std::max(motors, 0)), 0.0),
      recent_seq_(kRecentFrames, 0),
      recent_t_(kRecentFrames, 0.0),
      model_(sensors, motors) {
  if (sensors < 1 || motors < 1) {
    throw std::invalid_argument("RobotAnalysis needs at least one sensor and one motor");
  }
  make_spectra(rate_hz_);
}

bool RobotAnalysis::within_budget(const AnalysisSettings& settings, int n, int m, double rate_hz) {
  return rate_hz * (n * settings.sensors.window_s + m * settings.motors.window_s) <=
         kMaxSpectrumSamples;
}

bool RobotAnalysis::plausible_rate(double rate_hz) const {
  return rate_hz >= kMinSampleRateHz && rate_hz <= kMaxSampleRateHz &&
         within_budget(settings_, n_, m_, rate_hz) && rate_changes_ < kMaxRateChanges;
}

void RobotAnalysis::make_spectra(double rate_hz) {
  rate_hz_ = rate_hz;
  sensor_stft_.clear();
  motor_stft_.clear();
  for (int i = 0; i < n_; ++i) {
    sensor_stft_.push_back(std::make_unique<ShortTimeFourier>(rate_hz, settings_.sensors.window_s,
                                                              settings_.sensors.hop_s));
  }
  for (int j = 0; j < m_; ++j) {
    motor_stft_.push_back(std::make_unique<ShortTimeFourier>(rate_hz, settings_.motors.window_s,
                                                             settings_.motors.hop_s));
  }
}

bool RobotAnalysis::push_all(std::vector<std::unique_ptr<ShortTimeFourier>>& stft,
                             const double* v) {
  bool ready = false;
  for (std::size_t i = 0; i < stft.size(); ++i) ready = stft[i]->push(v[i]) || ready;
  return ready;
}

double RobotAnalysis::time_of_seq(std::uint64_t seq) const {
  const std::size_t slot = seq % kRecentFrames;
  if (recent_seq_[slot] == seq + 1) return recent_t_[slot];
  return last_sensor_t_ +
         (static_cast<double>(seq) - static_cast<double>(last_sensor_seq_)) / rate_hz_;
}

bool RobotAnalysis::add_sensors(std::uint64_t seq, double sim_time_s, const double* x, int n) {
  if (n != n_) {
    ++counters_.size_mismatches;
    return false;
  }
  bool ready = false;
  if (have_sensor_ && seq == last_sensor_seq_) {
    ++counters_.repeated_frames;
    return false;
  }
  if (have_sensor_ && seq < last_sensor_seq_) {  // the plant restarted: start the spectra again
    ++counters_.plant_restarts;
    for (auto& stft : sensor_stft_) stft->clear();
    for (auto& stft : motor_stft_) stft->clear();
    have_motor_ = false;
    rate_fixed_ = false;
    have_sensor_ = false;
    std::fill(recent_seq_.begin(), recent_seq_.end(), 0);
  }
  if (!have_sensor_) {
    first_sensor_seq_ = seq;
    first_sensor_t_ = sim_time_s;
  } else {
    if (!rate_fixed_ && seq > first_sensor_seq_ && sim_time_s > first_sensor_t_) {
      const double rate =
          static_cast<double>(seq - first_sensor_seq_) / (sim_time_s - first_sensor_t_);
      rate_fixed_ = true;
      if (!plausible_rate(rate)) {
        ++counters_.implausible_rates;
      } else if (std::abs(rate - rate_hz_) > 1e-3 * rate) {  // one sample was analysed: again
        ++rate_changes_;
        make_spectra(rate);
        ready = push_all(sensor_stft_, last_x_.data());
        if (have_motor_) push_all(motor_stft_, last_y_.data());
      }
    }
    const std::uint64_t gap = seq - last_sensor_seq_ - 1;
    counters_.missed_sensor_frames += gap;
    const std::uint64_t fill = std::min<std::uint64_t>(gap, sensor_stft_.front()->window_samples());
    for (std::uint64_t k = 0; k < fill; ++k)
      ready = push_all(sensor_stft_, last_x_.data()) || ready;
  }
  std::copy(x, x + n, last_x_.begin());
  ready = push_all(sensor_stft_, x) || ready;
  if (ready) sensor_spectrum_t_ = sim_time_s;
  have_sensor_ = true;
  last_sensor_seq_ = seq;
  last_sensor_t_ = sim_time_s;
  recent_seq_[seq % kRecentFrames] = seq + 1;
  recent_t_[seq % kRecentFrames] = sim_time_s;
  ++counters_.sensor_frames;
  return ready;
}

bool RobotAnalysis::add_motors(std::uint64_t seq, const double* y, int m) {
  if (m != m_) {
    ++counters_.size_mismatches;
    return false;
  }
  if (have_motor_ && seq <= last_motor_seq_) {
    if (seq == last_motor_seq_) ++counters_.repeated_frames;
    return false;  // a repeat, or an answer from before a plant restart
  }
  bool ready = false;
  if (have_motor_) {
    const std::uint64_t gap = seq - last_motor_seq_ - 1;
    counters_.missed_motor_frames += gap;
    const std::uint64_t fill = std::min<std::uint64_t>(gap, motor_stft_.front()->window_samples());
    for (std::uint64_t k = 0; k < fill; ++k) ready = push_all(motor_stft_, last_y_.data()) || ready;
  }
  std::copy(y, y + m, last_y_.begin());
  ready = push_all(motor_stft_, y) || ready;
  if (ready) motor_spectrum_t_ = time_of_seq(seq);
  have_motor_ = true;
  last_motor_seq_ = seq;
  ++counters_.motor_frames;
  return ready;
}

bool RobotAnalysis::add_model(const double* a_row_major, int n, int m) {
  if (n != n_ || m != m_) {
    ++counters_.size_mismatches;
    return false;
  }
  for (int i = 0; i < n * m; ++i) {
    if (!std::isfinite(a_row_major[i])) {
      ++counters_.non_finite_models;
      return false;
    }
  }
  model_summary_ = model_.analyse(a_row_major);
  ++counters_.state_samples;
  return true;
}

}  // namespace hk::monitor
