// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/circulation_laps.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hk/monitor/body_motion.hpp"

namespace hk::monitor {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double median_abs(const std::vector<double>& v, std::size_t from, std::size_t to) {
  std::vector<double> w;
  for (std::size_t i = from; i < to; ++i) w.push_back(std::abs(v[i]));
  if (w.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(w.begin(), w.begin() + static_cast<long>(w.size() / 2), w.end());
  return w[w.size() / 2];
}

std::size_t first_at_or_after(const std::vector<double>& t, double s) {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), s) - t.begin());
}

}  // namespace

std::vector<Lap> laps(const std::vector<double>& t, const std::vector<double>& px,
                      const std::vector<double>& py) {
  std::vector<double> angle(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) angle[i] = std::atan2(py[i], px[i]);
  angle = unwrap(angle);
  std::vector<Lap> out;
  std::size_t start = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double r = std::hypot(px[i], py[i]);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    const double turned = angle[i] - angle[start];
    if (std::abs(turned) < kTwoPi) continue;
    out.push_back({t[start], t[i], turned > 0 ? 1 : -1, lo, hi});
    start = i;
    lo = hi = r;
  }
  return out;
}

std::vector<CirculationEpisode> circulation_episodes(const std::vector<Lap>& laps,
                                                     double max_variation, int min_laps,
                                                     double min_radius_m) {
  // A lap's radii within +-max_variation of `mid`.
  const auto within = [&](const Lap& l, double mid) {
    return l.min_radius_m > min_radius_m && l.min_radius_m >= (1 - max_variation) * mid &&
           l.max_radius_m <= (1 + max_variation) * mid;
  };
  const auto own_mid = [](const Lap& l) { return (l.min_radius_m + l.max_radius_m) / 2; };
  std::vector<CirculationEpisode> out;
  std::size_t i = 0;
  while (i < laps.size()) {
    if (!within(laps[i], own_mid(laps[i]))) {
      ++i;
      continue;
    }
    // The next lap must turn the same way and lie within the band around the median mid radius
    // of the (up to) three laps before it: a radius that drifts slowly stays one episode.
    std::size_t j = i;
    while (j + 1 < laps.size() && laps[j + 1].direction == laps[i].direction) {
      std::vector<double> mids;
      for (std::size_t k = (j >= i + 2 ? j - 2 : i); k <= j; ++k) mids.push_back(own_mid(laps[k]));
      std::sort(mids.begin(), mids.end());
      if (!within(laps[j + 1], mids[mids.size() / 2])) break;
      ++j;
    }
    const int count = static_cast<int>(j - i + 1);
    if (count >= min_laps) {
      double lo = laps[i].min_radius_m, hi = laps[i].max_radius_m;
      for (std::size_t k = i; k <= j; ++k) {
        lo = std::min(lo, laps[k].min_radius_m);
        hi = std::max(hi, laps[k].max_radius_m);
      }
      out.push_back({laps[i].start_s, laps[j].end_s, count, laps[i].direction, (hi + lo) / 2,
                     (hi - lo) / (hi + lo)});
    }
    i = j + 1;
  }
  return out;
}

DetThroughEpisode det_a_through(const std::vector<double>& t, const std::vector<double>& det,
                                const CirculationEpisode& e, double settle_s, double after_s) {
  const std::size_t first = first_at_or_after(t, e.start_s);
  const std::size_t last = first_at_or_after(t, e.end_s);
  if (last < first + 2) throw std::invalid_argument("an episode with fewer than two states");
  DetThroughEpisode d;
  d.at_start = median_abs(det, first, first_at_or_after(t, e.start_s + settle_s));
  d.at_end = median_abs(det, first_at_or_after(t, e.end_s - settle_s), last);
  // Running medians over settle_s windows, one per window start.
  const auto running = [&](std::size_t from, std::size_t to, bool lowest) {
    double best = lowest ? std::numeric_limits<double>::infinity() : 0.0;
    for (std::size_t k = from; k < to; ++k) {
      const std::size_t end = first_at_or_after(t, t[k] + settle_s);
      if (end > to) break;
      const double m = median_abs(det, k, end);
      best = lowest ? std::min(best, m) : std::max(best, m);
    }
    return best;
  };
  d.lowest = running(first, last, true);
  if (!std::isfinite(d.lowest)) d.lowest = d.at_end;
  if (t.back() < e.end_s + after_s) {
    d.highest_after = std::numeric_limits<double>::quiet_NaN();
  } else {
    d.highest_after = running(last, first_at_or_after(t, e.end_s + after_s + settle_s), false);
  }
  return d;
}

}  // namespace hk::monitor
