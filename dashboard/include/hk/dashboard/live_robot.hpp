// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the dashboard shows of one robot, gathered between two frames of the page and written as
// one JSON text (frame_json):
//   sensors  seq, simulated time t (s) and x_i of every sensor frame since the last frame, and
//            the wall-clock stamps (ns, CLOCK_REALTIME) of the first and last of them (the
//            page's latency: from the frame's publication to its point drawn)
//   motors   seq and y_i of every motor frame since the last frame
//   model    per ControllerState: step, t, det A, the smallest and largest singular value of A,
//            the time-loop error E (Eq. 8) and |xi|; the newest A (n x m) and C (m x n)
//            row-major, and the learning switches then in force
//   spectra  the newest columns of the short-time Fourier transforms of the sensor and of the
//            motor channels (power per bin up to the monitor's --max-hz, bin k at k * bin_hz),
//            as the monitor's spectrogram files hold them (the same windows and hops)
//   path     the plant's position (x, y in m, world frame) per pose sample; beyond the frame's
//            bound it is thinned, not cut: every other pose kept is dropped and from then on
//            only every 2nd (4th, ...) one taken, so that a frame of a fast (lockstep) run still
//            spans its whole stretch of the path
//   params   the controller's answers on hk/param_status since the last frame (to anyone's
//            request: step, t, name, result, value, reason), and the parameters in force as
//            the answers told them (name -> value). An applied answer that is not a listing and
//            gives a name a new value is a change ("change": true; the page marks it on the
//            time axes).
//   health   the newest health of the plant and the controller (rate, deadline misses, overruns,
//            wake-up p99, learning frozen, the daemon's note)
//   dropped  samples not kept because a frame's bound was reached (counted, per kind)
// Every buffer is reserved at construction for `max_samples` entries per frame; what comes beyond
// them before the next frame is counted, not kept, so a frame has a bound and nothing grows with
// the run. Text from the wire (a daemon's note) is escaped by the JSON writer, and bytes that are
// not UTF-8 are replaced, never thrown on. Not thread-safe: the monitor's thread feeds and drains.

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace hk::dashboard {

// One ControllerState as the monitor analysed it.
struct ModelSample {
  std::uint64_t step = 0, seq = 0;
  double t = 0;  // simulated time of sensor frame seq, s
  double det_A = 0, sigma_min = 0, sigma_max = 0, E = 0, xi_norm = 0;
  const double* A = nullptr;  // n x m row-major
  const double* C = nullptr;  // m x n row-major
  bool learn_controller = false, learn_model = false, frozen = false;
};

// One answer of the controller on hk/param_status.
struct ParameterAnswer {
  std::uint64_t step = 0;  // the controller step at which it was handled
  double t = 0;            // simulated time then, s (the monitor's newest)
  std::string name, result, reason;
  double value = 0;      // the value now in force (or requested, when rejected)
  bool applied = false;  // in force from `step` on
  bool listing = false;  // an answer to a list or get request (the monitor's own): no change
};

struct DaemonHealthView {
  std::uint64_t steps = 0, deadline_misses = 0, overruns = 0, rejected_frames = 0;
  double rate_hz = 0, wakeup_p99_us = 0;
  bool learning_frozen = false;
  std::string note;
};

class LiveRobot {
 public:
  // Throws std::invalid_argument unless 1 <= n, m and max_samples >= 1.
  LiveRobot(std::string name, int sensors, int motors, std::size_t max_samples);

  void sensors(std::uint64_t seq, double t, const double* x, std::uint64_t stamp_ns = 0);
  void motors(std::uint64_t seq, const double* y);
  void model(const ModelSample& s);
  void pose(double t, double x_m, double y_m);
  // A new column of the STFT of every sensor (motors = false) or motor channel at time t (s):
  // `bins` powers per channel, channel after channel; bin k at k * bin_hz. At most
  // kMaxColumnsPerFrame columns of kMaxBins bins are kept per frame (more bins are cut).
  void spectrum(bool motors, double t, const double* powers, int bins, double bin_hz);
  static constexpr std::size_t kMaxColumnsPerFrame = 32;
  static constexpr int kMaxBins = 512;
  // daemon: "plant" or "controller" (others are ignored).
  void health(const std::string& daemon, const DaemonHealthView& h);
  // At most kMaxAnswersPerFrame answers per frame are kept, and kMaxParameters names in force.
  void parameter(const ParameterAnswer& answer);
  static constexpr std::size_t kMaxAnswersPerFrame = 64;
  static constexpr std::size_t kMaxParameters = 64;

  // The frame since the last call, then empties the buffers. Has `"type": "robot"`.
  std::string frame_json();
  // Whether anything arrived since the last frame.
  bool has_news() const;

  const std::string& name() const { return name_; }
  int sensor_count() const { return n_; }
  int motor_count() const { return m_; }

 private:
  struct Series {
    std::vector<std::uint64_t> seq;
    std::vector<double> values;  // row per sample
    std::uint64_t dropped = 0;
  };
  bool room(Series& s) const;
  struct Spectra {
    std::vector<double> t, power;  // per column: channels x bins
    int bins = 0;
    double bin_hz = 0;
    std::uint64_t dropped = 0;
  };
  void add_column(Spectra& s, int channels, double t, const double* powers, int bins,
                  double bin_hz);

  std::string name_;
  int n_, m_;
  std::size_t max_;
  Series sensors_, motors_, model_, path_;
  std::uint64_t path_seen_ = 0, path_stride_ = 1;  // poses since the frame; 1 in path_stride_ kept
  Spectra sensor_spectra_, motor_spectra_;
  std::uint64_t first_stamp_ns_ = 0, last_stamp_ns_ = 0;
  std::vector<double> A_, C_;
  bool have_matrices_ = false;
  bool learn_controller_ = false, learn_model_ = false, frozen_ = false;
  std::vector<std::pair<ParameterAnswer, bool>> answers_;  // and whether it is a change
  std::uint64_t dropped_answers_ = 0;
  std::map<std::string, double> in_force_;
  std::map<std::string, DaemonHealthView> health_;
  bool health_news_ = false;
};

}  // namespace hk::dashboard
