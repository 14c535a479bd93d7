// SPDX-License-Identifier: Apache-2.0
#pragma once
// Exp. II (Sec. 4.2, Fig. 2): "frequency jumps which gradually decay", measured on the dominant
// frequency of a motor channel (the strongest bin above DC of each STFT window, from its
// spectrogram file), not on a centroid that a noise floor moves.
//   dominant_peak  the strongest bin above DC and its share of the power above DC: a window whose
//                  peak holds less than min_share of it has no dominant frequency and counts as
//                  0 Hz (white noise spreads its power; over the 20 bins of a 2 s window up to
//                  10 Hz its peak still holds 20 % in about a fifth of the windows)
//   smoothed   a running median over smooth_s (windows centred on each sample)
//   baseline   at each sample, the median of the smoothed frequency over the trailing baseline_s
//   an episode the smoothed frequency rises from below baseline + jump/2 to above baseline + jump
//              within rise_s, then stays above baseline + jump/2 (the baseline frozen at the
//              rise) for at least decay_s after its peak, and takes at least half_decay_s from
//              the peak down to half its height over the baseline: a jump that decays gradually,
//              not a plateau that drops

#include <cstddef>
#include <vector>

namespace hk::monitor {

struct DominantPeak {
  double hz = 0, share = 0;
};
// f and power of one window's bins, in increasing f (f[0] may be DC).
DominantPeak dominant_peak(const double* f, const double* power, std::size_t bins);

// Per window of a spectrogram file's columns t, f, power (rows of one window together, windows
// in increasing t): the window times and their dominant peaks.
void dominant_peaks(const std::vector<double>& t, const std::vector<double>& f,
                    const std::vector<double>& power, std::vector<double>& times,
                    std::vector<DominantPeak>& peaks);

struct FrequencyEpisodeOptions {
  double min_share = 0.2;
  double smooth_s = 5.0;
  double baseline_s = 60.0;
  double jump_hz = 1.0;
  double rise_s = 5.0;
  double decay_s = 10.0;
  double half_decay_s = 5.0;
};

struct FrequencyEpisode {
  double start_s = 0, peak_s = 0, end_s = 0;
  double baseline_hz = 0, peak_hz = 0;
};

std::vector<double> running_median(const std::vector<double>& t, const std::vector<double>& v,
                                   double width_s);

// t increasing (a fixed hop), peaks the dominant peak at t.
std::vector<FrequencyEpisode> decaying_jumps(const std::vector<double>& t,
                                             const std::vector<DominantPeak>& peaks,
                                             const FrequencyEpisodeOptions& options);

// The mean of v over the samples whose t lies inside an episode, over that of the samples after
// from_s outside them (0 when either is empty).
double inside_over_outside(const std::vector<double>& t, const std::vector<double>& v,
                           const std::vector<FrequencyEpisode>& episodes, double from_s);

}  // namespace hk::monitor
