// SPDX-License-Identifier: Apache-2.0
#pragma once
// The monitor's view of one robot, fed sample by sample from hk/sensors, hk/motors, hk/state and
// hk/pose (plain values: no DDS in here). It keeps
//   - a short-time Fourier transform per channel (sensors x_i and motors y_i, each kind with its
//     own window and hop: the paper uses 2 s / 0.5 s for motors, 10 s windows for IR sensors),
//     fed at the control rate; the sample rate is the rate of the sensor frames in simulated time;
//   - det A and the singular values of A per ControllerState sample (ModelMatrixAnalysis);
//   - counters: samples analysed, samples missed (seq gaps), repeats (re-sent frames).
// Frames are taken in seq order: a repeated seq is ignored (lockstep re-sends), a gap is filled by
// holding the last value (so the spectra keep their time base) and counted, a seq going back is a
// plant restart: the spectra start again.
// Preconditions: n = sensor count, m = motor count, both >= 1; samples of other sizes are refused
// (the call returns false and counts a mismatch).
// The sample rate comes from the wire (two frames' seq and simulated time), so it sizes the
// spectra only within bounds: between kMinSampleRateHz and kMaxSampleRateHz (a plant's frames
// span 1e-4 s steps, one frame each, to 0.05 s steps, 1000 per frame), and with at most
// kMaxSpectrumSamples samples in the windows of all the robot's channels (10 s windows of 128 +
// 128 channels at 200 Hz; a 20-motor snake at 1 kHz with 10 s and 2 s windows holds 240000;
// about 36 bytes a sample, so 19 MB a robot and 600 MB for the monitor's 32), and at most
// kMaxRateChanges times in a robot's life (a plant restarted at another rate; a peer alternating
// two rates would otherwise have the spectra built anew every few frames). Another rate is not
// used: the spectra keep the rate they have, and the frame is counted (implausible_rates). A
// plant restart (seq going back) clears the spectra in place, building none anew.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hk/monitor/model_matrix_analysis.hpp"
#include "hk/monitor/short_time_fourier.hpp"

namespace hk::monitor {

struct SpectrumSettings {
  double window_s = 2.0;
  double hop_s = 0.5;
};

struct AnalysisSettings {
  SpectrumSettings sensors;             // STFT of x_i
  SpectrumSettings motors;              // STFT of y_i
  double fallback_sample_rate_hz = 50;  // until two sensor frames give the simulated rate
  std::string channel_names;            // the figures' channel titles (figure_script.hpp)
};

enum class SpectrumKind { kSensors, kMotors };

struct RobotCounters {
  std::uint64_t sensor_frames = 0;  // analysed
  std::uint64_t motor_frames = 0;
  std::uint64_t state_samples = 0;
  std::uint64_t pose_samples = 0;
  std::uint64_t missed_sensor_frames = 0;  // seq gaps
  std::uint64_t missed_motor_frames = 0;
  std::uint64_t repeated_frames = 0;  // the same seq again (ignored)
  std::uint64_t plant_restarts = 0;   // seq went back
  std::uint64_t size_mismatches = 0;
  std::uint64_t non_finite_models = 0;  // a ControllerState whose A held NaN or Inf (ignored)
  std::uint64_t implausible_rates = 0;  // a sample rate out of bounds (the spectra kept theirs)
};

class RobotAnalysis {
 public:
  static constexpr double kMinSampleRateHz = 0.01, kMaxSampleRateHz = 10000;
  static constexpr double kMaxSpectrumSamples = 1 << 19;
  static constexpr int kMaxRateChanges = 16;
  // The windows of a robot of n sensors and m motors at `rate_hz` hold at most
  // kMaxSpectrumSamples samples. The monitor's flags are checked with the wire's largest n and m
  // (monitor_flags.hpp), so a new robot's spectra at the fallback rate always fit.
  static bool within_budget(const AnalysisSettings& settings, int n, int m, double rate_hz);

  RobotAnalysis(int sensors, int motors, const AnalysisSettings& settings);
  const AnalysisSettings& settings() const { return settings_; }

  int sensors() const { return n_; }
  int motors() const { return m_; }

  // A sensor frame. Returns true when the sensor spectra were updated (see spectra()).
  bool add_sensors(std::uint64_t seq, double sim_time_s, const double* x, int n);
  // A motor frame answering sensor frame `seq`. Returns true when the motor spectra were updated.
  bool add_motors(std::uint64_t seq, const double* y, int m);
  // A ControllerState: A is n x m, row-major. Returns false on a size mismatch.
  bool add_model(const double* a_row_major, int n, int m);

  const std::vector<std::unique_ptr<ShortTimeFourier>>& spectra(SpectrumKind kind) const {
    return kind == SpectrumKind::kSensors ? sensor_stft_ : motor_stft_;
  }
  // Simulated time of the newest spectrum of a kind (the end of its window), in seconds.
  double spectrum_time_s(SpectrumKind kind) const {
    return kind == SpectrumKind::kSensors ? sensor_spectrum_t_ : motor_spectrum_t_;
  }
  const ModelMatrixSummary& model() const { return model_summary_; }
  bool has_model() const { return counters_.state_samples > 0; }
  const RobotCounters& counters() const { return counters_; }
  double sample_rate_hz() const { return rate_hz_; }
  double sim_time_s() const { return last_sensor_t_; }
  std::uint64_t last_sensor_seq() const { return last_sensor_seq_; }
  // Simulated time of a sensor seq: the frame's own time when it is one of the newest
  // kRecentFrames frames, else extrapolated from the newest frame and the sample rate. So the
  // time given to a motor frame or state does not depend on whether the sensor frames after it
  // have been taken yet (the records of a run do not depend on the order the topics arrive in).
  double time_of_seq(std::uint64_t seq) const;
  static constexpr std::size_t kRecentFrames = 256;

 private:
  bool plausible_rate(double rate_hz) const;
  void make_spectra(double rate_hz);
  bool push_all(std::vector<std::unique_ptr<ShortTimeFourier>>& stft, const double* v);

  int n_, m_;
  AnalysisSettings settings_;
  double rate_hz_;
  std::vector<std::unique_ptr<ShortTimeFourier>> sensor_stft_, motor_stft_;
  std::vector<double> last_x_, last_y_;
  std::vector<std::uint64_t> recent_seq_;  // seq + 1 of the frame in each slot (0: none)
  std::vector<double> recent_t_;
  bool have_sensor_ = false, have_motor_ = false, rate_fixed_ = false;
  int rate_changes_ = 0;
  std::uint64_t first_sensor_seq_ = 0, last_sensor_seq_ = 0, last_motor_seq_ = 0;
  double first_sensor_t_ = 0, last_sensor_t_ = 0;
  double sensor_spectrum_t_ = 0, motor_spectrum_t_ = 0;
  ModelMatrixAnalysis model_;
  ModelMatrixSummary model_summary_;
  RobotCounters counters_;
};

}  // namespace hk::monitor
