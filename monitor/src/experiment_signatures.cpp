// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/experiment_signatures.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "hk/monitor/record_table.hpp"

namespace hk::monitor {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double mean(const std::vector<double>& v, std::size_t from, std::size_t to) {
  if (to <= from) return 0.0;
  return std::accumulate(v.begin() + static_cast<long>(from), v.begin() + static_cast<long>(to),
                         0.0) /
         static_cast<double>(to - from);
}

// Rows whose key lies in [from, to).
std::pair<std::size_t, std::size_t> rows_between(const std::vector<double>& key, double from,
                                                 double to) {
  const auto lo = std::lower_bound(key.begin(), key.end(), from);
  const auto hi = std::lower_bound(key.begin(), key.end(), to);
  return {static_cast<std::size_t>(lo - key.begin()), static_cast<std::size_t>(hi - key.begin())};
}

void require_rows(const RecordTable& t, std::size_t rows, const std::string& what) {
  if (t.rows() < rows) {
    throw std::runtime_error(what + ": " + std::to_string(t.rows()) + " rows, need at least " +
                             std::to_string(rows));
  }
}

// The longest held mode over all channels of a dominant-frequency table with prefix x or y.
struct ModeSummary {
  double longest_s = 0;
  int modes = 0;
  int distinct = 0;
};

ModeSummary modes_of(const RecordTable& dominant, char prefix, int channels, double min_hold_s,
                     double tolerance_hz, double floor_hz) {
  ModeSummary s;
  std::vector<HeldMode> all;
  for (int c = 0; c < channels; ++c) {
    const std::string name = std::string(1, prefix) + std::to_string(c) + "_hz";
    const auto modes =
        held_modes(dominant.column("t"), dominant.column(name), min_hold_s, tolerance_hz, floor_hz);
    for (const auto& m : modes) s.longest_s = std::max(s.longest_s, m.duration_s());
    s.modes = std::max(s.modes, static_cast<int>(modes.size()));
    s.distinct = std::max(s.distinct, distinct_frequencies(modes, tolerance_hz));
    all.insert(all.end(), modes.begin(), modes.end());
  }
  return s;
}

int channels_with_prefix(const RecordTable& t, char prefix) {
  int n = 0;
  while (t.has(std::string(1, prefix) + std::to_string(n) + "_hz")) ++n;
  return n;
}

double rms(const RecordTable& motors, std::size_t from, std::size_t to) {
  double sum = 0;
  int m = 0;
  while (motors.has("y" + std::to_string(m))) ++m;
  for (int j = 0; j < m; ++j) {
    const auto& y = motors.column("y" + std::to_string(j));
    for (std::size_t i = from; i < to; ++i) sum += y[i] * y[i];
  }
  return to > from ? std::sqrt(sum / static_cast<double>((to - from) * static_cast<std::size_t>(m)))
                   : 0.0;
}

double largest_distance_from_start(const RecordTable& pose) {
  const auto& x = pose.column("px");
  const auto& y = pose.column("py");
  double best = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    best = std::max(best, std::hypot(x[i] - x.front(), y[i] - y.front()));
  }
  return best;
}

// Activity emerging from "do nothing": motor RMS of the last tenth over that of the first 2 s.
Signature activity(const RecordTable& motors, double threshold) {
  require_rows(motors, 1000, "motors.csv");
  const auto& t = motors.column("t");
  if (t.front() > 1.0) {
    throw std::runtime_error("motors.csv begins at t = " + std::to_string(t.front()) +
                             " s: the monitor missed the start of the run");
  }
  const auto early = rows_between(t, t.front(), t.front() + 2.0);
  const double first = rms(motors, early.first, std::max(early.second, early.first + 1));
  const double last = rms(motors, motors.rows() * 9 / 10, motors.rows());
  return {"activity_emerges", last / std::max(first, 1e-9), threshold, true,
          "motor RMS of the last tenth over that of the first 2 s"};
}

std::vector<Signature> deprivation(const std::string& dir, const SignatureOptions& o) {
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  require_rows(state, 20, "state.csv");
  require_rows(motors, static_cast<std::size_t>(o.switch_step) + 1000, "motors.csv");
  const auto& step = state.column("step");
  const auto before = rows_between(step, o.switch_step - 1000, o.switch_step);
  const auto end = rows_between(step, step.back() - 500, step.back() + 1);
  const auto& ratio = state.column("sv_ratio");
  // p^T A p with p = (1, 1)/sqrt 2: the model's gain along the driving direction.
  std::vector<double> along_p(state.rows());
  for (std::size_t i = 0; i < state.rows(); ++i) {
    along_p[i] = 0.5 * (state.column("A_0_0")[i] + state.column("A_0_1")[i] +
                        state.column("A_1_0")[i] + state.column("A_1_1")[i]);
  }
  // Steering y0 - y1 in blocks of 250 steps (5 s): before the switch, and the largest after it.
  const auto& y0 = motors.column("y0");
  const auto& y1 = motors.column("y1");
  std::vector<double> steer(y0.size());
  for (std::size_t i = 0; i < y0.size(); ++i) steer[i] = y0[i] - y1[i];
  const std::size_t block = 250;
  const auto variances = block_variances(steer, block);
  const std::size_t switch_block = static_cast<std::size_t>(o.switch_step) / block;
  const double quiet =
      mean(variances, std::min<std::size_t>(4, switch_block), switch_block);  // skip the start
  double loudest = 0;
  for (std::size_t k = switch_block + 1; k < variances.size(); ++k)
    loudest = std::max(loudest, variances[k]);
  return {
      {"sv_ratio_before_switch", mean(ratio, before.first, before.second), 0.25, false,
       "smallest/largest singular value of A, mean over the 1000 steps before the switch (A near "
       "the projector alpha p p^T)"},
      {"gain_along_p_before_switch", mean(along_p, before.first, before.second), 0.7, true,
       "p^T A p before the switch (A's p component approaches alpha)"},
      {"steering_variance_gain", loudest / std::max(quiet, 1e-12), 20.0, true,
       "largest variance of y0 - y1 in a 5 s block after the switch over its mean before "
       "(rotational actions appear)"},
      {"sv_ratio_at_end", mean(ratio, end.first, end.second), 0.7, true,
       "smallest/largest singular value of A over the last 500 steps (A back near alpha I)"},
  };
}

// Exp. II: the spectral centroid of y0 per STFT window (bins above 0 Hz), smoothed by a running
// median over 41 windows (about 20 s at a 0.5 s hop), after the first 20 s.
std::vector<Signature> wandering(const std::string& dir) {
  const RecordTable grid = RecordTable::load(dir + "/spectrogram_y0.csv");
  const auto& t = grid.column("t");
  const auto& f = grid.column("f");
  const auto& p = grid.column("power");
  std::vector<double> times, centroid;
  double num = 0, den = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (f[i] > 0) {
      num += f[i] * p[i];
      den += p[i];
    }
    if (i + 1 == t.size() || t[i + 1] != t[i]) {
      if (t[i] >= 20.0) {
        times.push_back(t[i]);
        centroid.push_back(den > 0 ? num / den : 0.0);
      }
      num = den = 0;
    }
  }
  if (centroid.size() < 40) {
    throw std::runtime_error(dir + ": " + std::to_string(centroid.size()) +
                             " motor spectra after 20 s, need 40 (about 40 s of data)");
  }
  const std::size_t half = 20;
  std::vector<double> smooth(centroid.size());
  for (std::size_t i = 0; i < centroid.size(); ++i) {
    const std::size_t lo = i >= half ? i - half : 0;
    const std::size_t hi = std::min(centroid.size(), i + half + 1);
    std::vector<double> w(centroid.begin() + static_cast<long>(lo),
                          centroid.begin() + static_cast<long>(hi));
    std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
    smooth[i] = w[w.size() / 2];
  }
  std::vector<double> sorted = smooth;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double range = sorted.back() - sorted.front();
  // Jumps to high frequencies that decay: the smoothed centroid rises 1 Hz above its median and
  // comes back within 0.5 Hz of it.
  int episodes = 0;
  bool high = false;
  for (double c : smooth) {
    if (!high && c > median + 1.0) high = true;
    if (high && c < median + 0.5) {
      high = false;
      ++episodes;
    }
  }
  return {{"centroid_range_hz", range, 1.5, true,
           "range of the motor spectrum's centroid (y0, 20 s running median): the frequency "
           "wanders"},
          {"decaying_high_frequency_jumps", static_cast<double>(episodes), 0.5, true,
           "times the smoothed centroid rose 1 Hz above its median and decayed back"}};
}

}  // namespace

std::vector<HeldMode> held_modes(const std::vector<double>& t, const std::vector<double>& hz,
                                 double min_hold_s, double tolerance_hz, double floor_hz) {
  std::vector<HeldMode> modes;
  std::size_t start = 0;
  for (std::size_t i = 1; i <= hz.size(); ++i) {
    if (i < hz.size() && std::abs(hz[i] - hz[start]) <= tolerance_hz) continue;
    const double duration = t[i - 1] - t[start];
    if (duration >= min_hold_s && hz[start] > floor_hz) {
      double sum = 0;
      for (std::size_t k = start; k < i; ++k) sum += hz[k];
      modes.push_back({t[start], t[i - 1], sum / static_cast<double>(i - start)});
    }
    start = i;
  }
  return modes;
}

int distinct_frequencies(const std::vector<HeldMode>& modes, double tolerance_hz) {
  std::vector<double> f;
  for (const auto& m : modes) f.push_back(m.hz);
  std::sort(f.begin(), f.end());
  int distinct = 0;
  double last = -1e300;
  for (double v : f) {
    if (v - last > tolerance_hz) {
      ++distinct;
      last = v;
    }
  }
  return distinct;
}

Circulation circulation(const std::vector<double>& t, const std::vector<double>& px,
                        const std::vector<double>& py, double window_s, double max_cv,
                        double min_radius_m) {
  Circulation best;
  const std::size_t n = t.size();
  if (n < 3) return best;
  // Unwrapped polar angle.
  std::vector<double> angle(n);
  angle[0] = std::atan2(py[0], px[0]);
  for (std::size_t i = 1; i < n; ++i) {
    double d = std::atan2(py[i], px[i]) - std::atan2(py[i - 1], px[i - 1]);
    if (d > kTwoPi / 2) d -= kTwoPi;
    if (d < -kTwoPi / 2) d += kTwoPi;
    angle[i] = angle[i - 1] + d;
  }
  double run_start = -1, run_radius_sum = 0;
  std::size_t run_first = 0, run_windows = 0;
  std::size_t lo = 0;
  double sum = 0, sum2 = 0;
  for (std::size_t hi = 0; hi < n; ++hi) {
    const double r = std::hypot(px[hi], py[hi]);
    sum += r;
    sum2 += r * r;
    while (t[hi] - t[lo] > window_s) {
      const double rl = std::hypot(px[lo], py[lo]);
      sum -= rl;
      sum2 -= rl * rl;
      ++lo;
    }
    const bool full = t[hi] - t.front() >= window_s;
    const double count = static_cast<double>(hi - lo + 1);
    const double m = sum / count;
    const double sd = std::sqrt(std::max(0.0, sum2 / count - m * m));
    const bool ok = full && m > min_radius_m && sd / m < max_cv;
    if (ok && run_start < 0) {
      run_start = t[lo];
      run_first = lo;
      run_radius_sum = 0;
      run_windows = 0;
    }
    if (ok) {
      run_radius_sum += m;
      ++run_windows;
    }
    if ((!ok || hi + 1 == n) && run_start >= 0) {
      const std::size_t last = ok ? hi : hi - 1;
      const double duration = t[last] - run_start;
      if (duration > best.duration_s) {
        best.duration_s = duration;
        best.turns = std::abs(angle[last] - angle[run_first]) / kTwoPi;
        best.radius_m = run_radius_sum / static_cast<double>(run_windows);
        best.start_s = run_start;
      }
      run_start = -1;
    }
  }
  return best;
}

std::vector<double> block_variances(const std::vector<double>& v, std::size_t block) {
  std::vector<double> out;
  for (std::size_t k = 0; block > 1 && (k + 1) * block <= v.size(); ++k) {
    const double m = mean(v, k * block, (k + 1) * block);
    double s = 0;
    for (std::size_t i = k * block; i < (k + 1) * block; ++i) s += (v[i] - m) * (v[i] - m);
    out.push_back(s / static_cast<double>(block));
  }
  return out;
}

std::vector<std::string> experiment_ids() {
  return {"wheeled-deprivation", "wheeled-wandering", "sphere-axis-flat", "sphere-ir-flat",
          "sphere-axis-basin"};
}

std::vector<Signature> experiment_signatures(const std::string& id, const std::string& dir,
                                             const SignatureOptions& o) {
  if (id == "wheeled-deprivation") return deprivation(dir, o);
  const auto ids = experiment_ids();
  if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
    throw std::runtime_error("no signatures for experiment '" + id + "'");
  }
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  if (id == "wheeled-wandering") return wandering(dir);
  const RecordTable dominant = RecordTable::load(dir + "/dominant_sensors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  require_rows(dominant, 20, "dominant_sensors.csv");
  const int channels = channels_with_prefix(dominant, 'x');
  const bool ir = id == "sphere-ir-flat";
  const ModeSummary s = modes_of(dominant, 'x', channels, ir ? 20.0 : 10.0, 0.1, 0.15);
  std::vector<Signature> out = {
      activity(motors, 3.0),
      {"longest_rolling_mode_s", s.longest_s, ir ? 30.0 : 20.0, true,
       "longest stretch of a dominant sensor frequency (above 0.15 Hz: rolling, not drift) held "
       "within 0.1 Hz"},
      {"distinct_rolling_modes", static_cast<double>(s.distinct), 1.5, true,
       "distinct frequencies among the held modes (the mode changes over time)"}};
  if (id != "sphere-axis-basin") {
    out.push_back({"travel_m", largest_distance_from_start(pose), 5.0, true,
                   "largest distance from the start (the sphere travels)"});
    return out;
  }
  const Circulation c =
      circulation(pose.column("t"), pose.column("px"), pose.column("py"), 10.0, 0.15, 0.3);
  out.push_back({"circulation_turns", c.turns, 2.0, true,
                 "turns around the basin's centre in the longest stretch at near-constant radius "
                 "(radius CV < 0.15 over 10 s windows)"});
  // det A falls while a mode lasts and recovers: the largest drop of |det A| from a running
  // maximum to a minimum that is followed by a recovery to at least half that maximum.
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  require_rows(state, 20, "state.csv");
  const auto& det = state.column("det_A");
  int recoveries = 0;
  double peak = std::abs(det.front()), trough = peak;
  bool fallen = false;
  for (double d : det) {
    const double v = std::abs(d);
    if (!fallen) {
      if (v > peak) peak = trough = v;
      if (v < 0.2 * peak) {
        fallen = true;
        trough = v;
      }
    } else {
      trough = std::min(trough, v);
      if (v > 0.5 * peak) {
        ++recoveries;
        fallen = false;
        peak = trough = v;
      }
    }
  }
  out.push_back({"det_A_fall_and_recovery", static_cast<double>(recoveries), 0.5, true,
                 "times |det A| fell below 0.2x its running peak and recovered above 0.5x it"});
  return out;
}

}  // namespace hk::monitor
