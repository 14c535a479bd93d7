// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/frequency_episodes.hpp"

#include <algorithm>
#include <cmath>

namespace hk::monitor {
namespace {

double median_of(std::vector<double> w) {
  std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
  return w[w.size() / 2];
}

}  // namespace

std::vector<double> running_median(const std::vector<double>& t, const std::vector<double>& v,
                                   double width_s) {
  std::vector<double> out(v.size());
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    while (t[lo] < t[i] - width_s / 2) ++lo;
    while (hi < v.size() && t[hi] <= t[i] + width_s / 2) ++hi;
    out[i] = median_of(
        std::vector<double>(v.begin() + static_cast<long>(lo), v.begin() + static_cast<long>(hi)));
  }
  return out;
}

DominantPeak dominant_peak(const double* f, const double* power, std::size_t bins) {
  DominantPeak peak;
  double total = 0, best = -1;
  for (std::size_t k = 0; k < bins; ++k) {
    if (f[k] <= 0) continue;
    total += power[k];
    if (power[k] > best) {
      best = power[k];
      peak.hz = f[k];
    }
  }
  peak.share = total > 0 ? best / total : 0.0;
  return peak;
}

void dominant_peaks(const std::vector<double>& t, const std::vector<double>& f,
                    const std::vector<double>& power, std::vector<double>& times,
                    std::vector<DominantPeak>& peaks) {
  times.clear();
  peaks.clear();
  std::size_t start = 0;
  for (std::size_t i = 1; i <= t.size(); ++i) {
    if (i < t.size() && t[i] == t[start]) continue;
    times.push_back(t[start]);
    peaks.push_back(dominant_peak(f.data() + start, power.data() + start, i - start));
    start = i;
  }
}

std::vector<FrequencyEpisode> decaying_jumps(const std::vector<double>& t,
                                             const std::vector<DominantPeak>& peaks,
                                             const FrequencyEpisodeOptions& o) {
  std::vector<double> hz(peaks.size());
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    hz[i] = peaks[i].share >= o.min_share ? peaks[i].hz : 0.0;
  }
  const std::vector<double> f = running_median(t, hz, o.smooth_s);
  std::vector<double> baseline(f.size());
  std::size_t lo = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    while (t[lo] < t[i] - o.baseline_s) ++lo;
    baseline[i] = median_of(std::vector<double>(f.begin() + static_cast<long>(lo),
                                                f.begin() + static_cast<long>(i + 1)));
  }
  std::vector<FrequencyEpisode> out;
  std::size_t last_low = 0;  // the newest sample below baseline + jump / 2
  std::size_t i = 0;
  while (i < f.size()) {
    if (f[i] < baseline[i] + o.jump_hz / 2) last_low = i;
    if (t[i] - t.front() < o.baseline_s / 2 || f[i] <= baseline[i] + o.jump_hz ||
        t[i] - t[last_low] > o.rise_s) {
      ++i;
      continue;
    }
    FrequencyEpisode e;
    e.start_s = t[last_low];
    e.baseline_hz = baseline[last_low];
    std::size_t peak = i, j = i;
    while (j + 1 < f.size() && f[j + 1] >= e.baseline_hz + o.jump_hz / 2) {
      ++j;
      if (f[j] >= f[peak]) peak = j;  // the last sample at the top: where the decay begins
    }
    e.peak_s = t[peak];
    e.peak_hz = f[peak];
    e.end_s = t[j];
    // Gradual: from the peak it takes at least half_decay_s to come down to half its height.
    const double half = e.baseline_hz + (e.peak_hz - e.baseline_hz) / 2;
    std::size_t h = peak;
    while (h < j && f[h] > half) ++h;
    if (e.end_s - e.peak_s >= o.decay_s && t[h] - e.peak_s >= o.half_decay_s && j + 1 < f.size()) {
      out.push_back(e);
    }
    i = j + 1;
    last_low = std::min(i, f.size() - 1);
  }
  return out;
}

double inside_over_outside(const std::vector<double>& t, const std::vector<double>& v,
                           const std::vector<FrequencyEpisode>& episodes, double from_s) {
  double in = 0, out = 0;
  std::size_t n_in = 0, n_out = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool inside = std::any_of(episodes.begin(), episodes.end(), [&](const auto& e) {
      return t[i] >= e.start_s && t[i] <= e.end_s;
    });
    if (inside) {
      in += v[i];
      ++n_in;
    } else if (t[i] >= from_s) {
      out += v[i];
      ++n_out;
    }
  }
  if (n_in == 0 || n_out == 0 || out == 0) return 0.0;
  return (in / static_cast<double>(n_in)) / (out / static_cast<double>(n_out));
}

}  // namespace hk::monitor
