// SPDX-License-Identifier: Apache-2.0
#pragma once
// Circulation in the basin (Sec. 4.4, Fig. 5: "the circulation in the basin at a constant
// height"), from the path (pose.csv) and the model (state.csv).
//   laps                  the path cut into laps around the basin's centre: a lap ends where the
//                         unwrapped polar angle has turned 2 pi (either way) from the lap's start;
//                         its radius figures are those of the samples in it
//   circulation_episodes  runs of at least min_laps consecutive laps turning the same way, each
//                         with its radii within +-max_variation of the median mid radius of the
//                         (up to) three laps before it, and above min_radius_m: constant height
//                         (the basin's height is a function of the radius), a slow drift allowed
//   det_a_through         what |det A| does over an episode: its median over the first and over
//                         the last settle_s of it, its smallest running median (over settle_s)
//                         inside it, and its largest running median in the after_s that follow
//                         (NaN when the run ends before that). fall() = start / end, recovery()
//                         = the largest after it / its end: a det A that only fluctuates inside
//                         the episode does not pass for a recovery

#include <vector>

namespace hk::monitor {

struct Lap {
  double start_s = 0, end_s = 0;
  int direction = 0;  // +1 anticlockwise, -1 clockwise (seen from above)
  double min_radius_m = 0, max_radius_m = 0;
};

struct CirculationEpisode {
  double start_s = 0, end_s = 0;
  int laps = 0;
  int direction = 0;
  double radius_m = 0;          // mid radius (max + min) / 2
  double radius_variation = 0;  // (max - min) / (max + min) over the whole episode
};

std::vector<Lap> laps(const std::vector<double>& t, const std::vector<double>& px,
                      const std::vector<double>& py);
std::vector<CirculationEpisode> circulation_episodes(const std::vector<Lap>& laps,
                                                     double max_variation, int min_laps,
                                                     double min_radius_m);

struct DetThroughEpisode {
  double at_start = 0, at_end = 0;  // medians of |det A|
  double lowest = 0;                // smallest running median inside
  double highest_after = 0;         // largest running median in (end, end + after_s]; NaN: none
  double fall() const { return at_start / (at_end > 0 ? at_end : 1e-300); }
  double recovery() const { return highest_after / (at_end > 0 ? at_end : 1e-300); }
};

// t and det of state.csv (t increasing). Throws std::invalid_argument when the episode holds
// fewer than two samples.
DetThroughEpisode det_a_through(const std::vector<double>& t, const std::vector<double>& det,
                                const CirculationEpisode& episode, double settle_s, double after_s);

}  // namespace hk::monitor
