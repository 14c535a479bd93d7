// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/experiment_signatures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "hk/monitor/body_motion.hpp"
#include "hk/monitor/circulation_laps.hpp"
#include "hk/monitor/frequency_episodes.hpp"
#include "hk/monitor/joint_modes.hpp"
#include "hk/monitor/record_table.hpp"

namespace hk::monitor {
namespace {

constexpr double kTwoPi = 6.283185307179586;
// The snake's modes (snake_modes()): held 30 s, oscillating, locked.
constexpr double kHeldMode_s = 30.0, kOscillating = 0.25, kLocked = 0.7;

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

int columns_with_prefix(const RecordTable& t, const std::string& prefix) {
  int n = 0;
  while (t.has(prefix + std::to_string(n))) ++n;
  return n;
}

double rms(const RecordTable& motors, std::size_t from, std::size_t to) {
  const int m = columns_with_prefix(motors, "y");
  double sum = 0;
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

// Over a set of modes (indices into s.modes): the length-weighted mean of value(mode); 0 for none.
template <typename Value>
double length_weighted(const SnakeModes& s, const std::vector<std::size_t>& set, Value value) {
  double sum = 0, time = 0;
  for (std::size_t i : set) {
    sum += s.modes[i].duration_s() * value(s.modes[i]);
    time += s.modes[i].duration_s();
  }
  return time > 0 ? sum / time : 0.0;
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
          "motor RMS of the last tenth of the run over that of its first 2 s"};
}

std::vector<std::array<double, 4>> orientations(const RecordTable& pose) {
  const auto &w = pose.column("qw"), &x = pose.column("qx"), &y = pose.column("qy"),
             &z = pose.column("qz");
  std::vector<std::array<double, 4>> q(pose.rows());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = {w[i], x[i], y[i], z[i]};
  return q;
}

std::vector<std::array<double, 3>> body_rates(const RecordTable& pose) {
  const auto q = orientations(pose);
  const auto &wx = pose.column("wx"), &wy = pose.column("wy"), &wz = pose.column("wz");
  std::vector<std::array<double, 3>> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double w[3] = {wx[i], wy[i], wz[i]};
    out[i] = body_angular_velocity(q[i].data(), w);
  }
  return out;
}

// Exp. I (Fig. 1). A starts at the unit matrix; with C fixed the robot drives along p only and
// model damping erodes A's gain along q (orthogonal to p): deprivation from the dynamics. After
// the switch the robot rotates, and later drives straight and rotates by turns; A comes back.
std::vector<Signature> deprivation(const std::string& dir, const SignatureOptions& o) {
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  require_rows(state, 20, "state.csv");
  require_rows(motors, static_cast<std::size_t>(o.switch_step) + 1000, "motors.csv");
  const auto& step = state.column("step");
  const auto& a00 = state.column("A_0_0");
  const auto& a01 = state.column("A_0_1");
  const auto& a10 = state.column("A_1_0");
  const auto& a11 = state.column("A_1_1");
  // p = (1, 1)/sqrt 2, q = (1, -1)/sqrt 2: p^T A p and q^T A q.
  std::vector<double> along_p(state.rows()), along_q(state.rows());
  for (std::size_t i = 0; i < state.rows(); ++i) {
    along_p[i] = 0.5 * (a00[i] + a01[i] + a10[i] + a11[i]);
    along_q[i] = 0.5 * (a00[i] - a01[i] - a10[i] + a11[i]);
  }
  const auto before = rows_between(step, o.switch_step - 500, o.switch_step);
  const auto at_2000 = rows_between(step, 1900, 2100);
  const auto end = rows_between(step, step.back() - 500, step.back() + 1);
  const double q_before = mean(along_q, before.first, before.second);
  const double q_2000 = mean(along_q, at_2000.first, at_2000.second);
  // Steps after the switch until A has learnt q back (q^T A q above 0.5); the rest of the run when
  // it never does. With learning off this is babbling: the same motor noise, no purpose.
  const double after_switch = step.back() - o.switch_step;
  double relearnt = after_switch;
  for (std::size_t i = before.second; i < state.rows(); ++i) {
    if (along_q[i] > 0.5) {
      relearnt = step[i] - o.switch_step;
      break;
    }
  }

  // After the switch: the heading's range; and, from 1000 steps after the switch on, the share of
  // 1 s windows of the robot's motion (from its pose) in which it rotates (the heading turns by
  // more than 1 rad). A robot that stands and jitters, its wheels flipping, turns in none.
  const auto& pose_seq = pose.column("seq");
  const auto q = orientations(pose);
  std::vector<double> heading;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (pose_seq[i] >= o.switch_step) heading.push_back(heading_rad(q[i].data()));
  }
  heading = unwrap(heading);
  const double turned = heading.empty() ? 0.0
                                        : *std::max_element(heading.begin(), heading.end()) -
                                              *std::min_element(heading.begin(), heading.end());
  std::size_t windows = 0, rotating = 0;
  for (std::size_t k = 1000; k + 50 < heading.size(); k += 50) {
    ++windows;
    rotating += std::abs(heading[k + 50] - heading[k]) > 1.0;
  }
  const auto share = [&](std::size_t count) {
    return windows > 0 ? static_cast<double>(count) / static_cast<double>(windows) : 0.0;
  };
  // A towards the unit matrix (times alpha, the p gain the model had learnt): both gains back.
  const double alpha = mean(along_p, before.first, before.second);
  const double gains_at_end =
      std::min(mean(along_p, end.first, end.second), mean(along_q, end.first, end.second)) /
      std::max(alpha, 1e-12);
  return {
      {"orthogonal_gain_before_switch", q_before, 0.25, false,
       "q^T A q (q orthogonal to the driving direction p) over the 500 steps before the switch: "
       "the model has lost the unexcited direction"},
      {"orthogonal_gain_fall", q_before / std::max(std::abs(q_2000), 1e-12), 0.5, false,
       "q^T A q before the switch over its value at step 2000: it falls by the dynamics"},
      {"gain_along_p_before_switch", mean(along_p, before.first, before.second), 0.7, true,
       "p^T A p before the switch: the excited direction is kept"},
      {"heading_turned_after_switch_rad", turned, kTwoPi, true,
       "range of the robot's unwrapped heading after the switch: it rotates, at least a full turn"},
      {"rotating_window_share", share(rotating), 0.2, true,
       "share of 1 s windows, from 1000 steps after the switch, in which the heading turns by "
       "more than 1 rad"},
      {"rotating_window_share_at_most", share(rotating), 0.8, false,
       "the same share below 0.8: the robot does not only rotate (\"later both straight and "
       "rotational modes are equally visited\"); a robot that stands and jitters turns in no "
       "window"},
      {"gains_at_end_over_alpha", gains_at_end, 0.7, true,
       "the smaller of p^T A p and q^T A q over the last 500 steps, over p^T A p before the "
       "switch: A back near alpha I, not only round"},
      {"orthogonal_relearnt_after_steps", relearnt, 0.9 * after_switch, false,
       "steps after the switch until q^T A q exceeds 0.5 again (the whole rest of the run when it "
       "never does): against babbling, learning off with the same motor noise"},
  };
}

// inside_over_outside() of the episodes over the largest of it for the episodes moved by k/20 of
// the run (k = 1..19, wrapping around): above 1 when the model error is higher during the
// episodes than at 19 other times of the run with the same pattern of episodes.
double above_chance(const std::vector<double>& t, const std::vector<double>& v,
                    const std::vector<FrequencyEpisode>& episodes, double from_s) {
  if (episodes.empty() || t.empty()) return 0.0;
  const double ratio = inside_over_outside(t, v, episodes, from_s);
  const double span = t.back() - from_s;
  double chance = 0;
  for (int k = 1; k < 20; ++k) {
    std::vector<FrequencyEpisode> moved = episodes;
    for (auto& e : moved) {
      const double length = e.end_s - e.start_s;
      e.start_s = from_s + std::fmod(e.start_s - from_s + span * k / 20.0, span);
      e.end_s = e.start_s + length;
    }
    chance = std::max(chance, inside_over_outside(t, v, moved, from_s));
  }
  return chance > 0 ? ratio / chance : 0.0;
}

// Exp. II (Fig. 2): jumps of y0's dominant frequency that decay gradually, more model error then.
std::vector<Signature> wandering(const std::string& dir) {
  const RecordTable grid = RecordTable::load(dir + "/spectrogram_y0.csv");
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  require_rows(state, 20, "state.csv");
  std::vector<double> t;
  std::vector<DominantPeak> peaks;
  dominant_peaks(grid.column("t"), grid.column("f"), grid.column("power"), t, peaks);
  if (t.size() < 240) {
    throw std::runtime_error(dir + ": " + std::to_string(t.size()) +
                             " motor spectra, need 240 (about 2 minutes)");
  }
  const auto episodes = decaying_jumps(t, peaks, FrequencyEpisodeOptions{});
  const double minutes = (t.back() - t.front()) / 60.0;
  return {{"decaying_jumps_per_10_min", episodes.size() * 10.0 / std::max(minutes, 1e-9), 1.5, true,
           "rises of y0's dominant frequency (a peak holding 20 % of the power above DC; 5 s "
           "running median) 1 Hz above its trailing 60 s median within 5 s that decay over 10 s "
           "or more, per 10 minutes"},
          {"model_error_during_jumps",
           above_chance(state.column("t"), state.column("xi_norm"), episodes, 30.0), 1.0, true,
           "mean model error |xi| during those episodes over its mean outside them (after 30 s), "
           "over the largest such ratio of the same episodes shifted in time by 19 fixed offsets "
           "(a permutation test at 5 %): the model does not understand the high frequency modes "
           "well"}};
}

RollingModeOptions rolling_options() {
  RollingModeOptions r;
  r.window_s = 1.0;
  r.min_speed_rad_s = 1.0;
  r.max_angle_deg = 20.0;
  r.min_hold_s = 30.0;
  return r;
}

// Exp. III (Fig. 3): rolling modes about axes fixed in the body, several, about different axes.
std::vector<Signature> rolling(const std::string& dir) {
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  require_rows(pose, 1000, "pose.csv");
  const auto& t = pose.column("t");
  const auto modes = rolling_modes(t, body_rates(pose), rolling_options());
  double longest = 0;
  for (const auto& m : modes) longest = std::max(longest, m.duration_s());
  const double per_20_min =
      separate_modes(modes, 5.0, 45.0) * 1200.0 / std::max(t.back() - t.front(), 1e-9);
  return {activity(motors, 3.0),
          {"longest_body_axis_mode_s", longest, 30.0, true,
           "longest stretch of 1 s windows whose mean body angular velocity exceeds 1 rad/s "
           "within 20 degrees of the stretch's first window: rolling about a body axis"},
          {"body_axis_modes_per_20_min", per_20_min, 2.5, true,
           "such modes of at least 30 s, per 20 minutes, each after 5 s without a mode or about an "
           "axis 45 degrees from the one before: new stable rolling periods"},
          {"body_axes_of_modes", static_cast<double>(distinct_axes(modes, 45.0)), 1.5, true,
           "body axes among the modes more than 45 degrees apart: rolling about different axes"},
          {"travel_m", largest_distance_from_start(pose), 5.0, true,
           "largest distance from the start (the sphere travels)"}};
}

// Exp. III with infra-red sensors (Fig. 4): rolling modes of different speeds and a rest.
std::vector<Signature> infrared(const std::string& dir) {
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  require_rows(pose, 1000, "pose.csv");
  const auto& t = pose.column("t");
  const auto rates = body_rates(pose);
  const auto modes = rolling_modes(t, rates, rolling_options());
  double longest = 0;
  for (const auto& m : modes) longest = std::max(longest, m.duration_s());
  int rests = 0;
  for (const auto& s : resting_stretches(t, rates, 1.0, 0.3, 10.0)) rests += s.start_s > 60.0;
  return {activity(motors, 3.0),
          {"longest_body_axis_mode_s", longest, 30.0, true,
           "longest rolling about a body axis (as for the axis sensors): rolling about a slider "
           "axis"},
          {"mode_speed_levels", static_cast<double>(speed_levels(modes, 1.5)), 1.5, true,
           "speeds among those modes that differ by a factor of 1.5 or more: modes of different "
           "velocities"},
          {"resting_modes", static_cast<double>(rests), 0.5, true,
           "stretches of 10 s or more after the first minute with the body turning slower than "
           "0.3 rad/s"},
          {"travel_m", largest_distance_from_start(pose), 5.0, true,
           "largest distance from the start (the sphere travels)"}};
}

// Exp. IV (Fig. 5): circulation in the basin at constant height, det A falling during it and
// recovering after it.
// An episode's span with det A through it (det_a_through(), 5 s medians, 30 s after).
EpisodeSpan span_of(const CirculationEpisode& e, const RecordTable& pose, const RecordTable& state,
                    const std::vector<std::array<double, 3>>& rates) {
  EpisodeSpan span;
  span.start_s = e.start_s;
  span.end_s = e.end_s;
  span.laps = e.laps;
  const auto& t = pose.column("t");
  const auto first = std::lower_bound(t.begin(), t.end(), e.start_s);
  span.start_seq = static_cast<std::uint64_t>(
      pose.column("seq")[first == t.end() ? t.size() - 1 : first - t.begin()]);
  const auto last = std::lower_bound(t.begin(), t.end(), e.end_s);
  span.axis_fixity = axis_fixity(rates, static_cast<std::size_t>(first - t.begin()),
                                 static_cast<std::size_t>(last - t.begin()), 1.0);
  const DetThroughEpisode d = det_a_through(state.column("t"), state.column("det_A"), e, 5.0, 30.0);
  span.fall = d.fall();
  span.recovery_window = std::isfinite(d.highest_after);
  span.recovery = span.recovery_window ? d.recovery() : 0.0;
  return span;
}

// With o.frozen_episode_*: the frozen-C control, det A over the given episode's times. The spans
// of the episodes found go to `found`.
std::vector<Signature> basin(const std::string& dir, const SignatureOptions& o,
                             std::vector<EpisodeSpan>& found) {
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  require_rows(pose, 1000, "pose.csv");
  require_rows(state, 20, "state.csv");
  found.clear();
  int most_laps = 0;
  const auto rates = body_rates(pose);
  for (const auto& e : circulation_episodes(
           laps(pose.column("t"), pose.column("px"), pose.column("py")), 0.10, 3, 0.3)) {
    most_laps = std::max(most_laps, e.laps);
    found.push_back(span_of(e, pose, state, rates));
  }
  std::vector<EpisodeSpan> measured = found;
  if (o.frozen_episode_start_s >= 0) {
    CirculationEpisode given;
    given.start_s = o.frozen_episode_start_s;
    given.end_s = o.frozen_episode_end_s;
    measured = {span_of(given, pose, state, rates)};
  }
  double fall = measured.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  double recovery = 0.0;
  bool recovery_seen = false;
  for (const auto& e : measured) {
    fall = std::min(fall, e.fall);
    if (e.recovery_window) {
      recovery = recovery_seen ? std::min(recovery, e.recovery) : e.recovery;
      recovery_seen = true;
    }
  }
  return {activity(motors, 3.0),
          {"circulation_laps", static_cast<double>(most_laps), 2.5, true,
           "laps in the longest circulation episode: consecutive laps around the centre the same "
           "way with the radius within +-10 % (constant height)"},
          {"det_A_fall_in_circulation", fall, 2.0, true,
           "smallest, over the episodes, of |det A| at the start over |det A| at the end (5 s "
           "medians): det A falls while the mode lasts"},
          {"det_A_recovery_after_circulation", recovery, 2.0, true,
           "smallest, over the episodes that end 30 s before the run, of the highest |det A| in "
           "those 30 s over its value at the episode's end (5 s medians): it recovers"}};
}

// The snake's collective modes (issue 16; Sec. 5 of the paper): held modes of the joint angles
// (joint_modes.hpp) that oscillate with neighbours at a fixed phase lag (a wave) and are carried
// by fewer components than the same joints moving on their own; the body travelling; against
// babbling, the model's third direction learnt early.
std::vector<Signature> collective_modes(const std::string& dir, const SignatureOptions& o,
                                        std::vector<Measure>* measures) {
  const RecordTable motors = RecordTable::load(dir + "/motors.csv");
  const RecordTable pose = RecordTable::load(dir + "/pose.csv");
  const RecordTable state = RecordTable::load(dir + "/state.csv");
  require_rows(state, 20, "state.csv");
  if (!state.has("sv2")) throw std::runtime_error(dir + ": a snake's model needs 3 gains or more");
  const SnakeModes s = snake_modes(dir, o.joint_axes);
  if (measures != nullptr) *measures = snake_measures(s);
  double longest = 0;
  for (const auto& m : s.modes) longest = std::max(longest, m.duration_s());
  double wave_time = 0;
  for (std::size_t i : s.waves) wave_time += s.modes[i].duration_s();
  const double locking =
      length_weighted(s, s.held, [](const JointMode& m) { return m.median_phase_locking(); });
  const double excess = length_weighted(s, s.waves, [](const JointMode& m) {
    return m.window_leading_share - m.independent_leading_share;
  });
  const auto& step = state.column("step");
  const auto& third = state.column("sv2");
  double learnt = step.back();
  for (std::size_t i = 0; i < state.rows(); ++i) {
    if (third[i] > 0.4) {
      learnt = step[i];
      break;
    }
  }
  return {
      activity(motors, 3.0),
      {"longest_held_mode_s", longest, kHeldMode_s, true,
       "longest held mode: 10 s windows (every 5 s) of joint-angle RMS 0.1 rad or more whose "
       "leading 2-D principal subspace overlaps the mode's first window's by 0.5 or more"},
      {"held_phase_locking", locking, 0.5, true,
       "over the held modes of 30 s or more that oscillate (a quarter of the joints' power "
       "between 0.4 and 5 Hz), weighted by their length: the median over neighbouring joints of "
       "the phase locking of their lag at the mode's dominant frequency over 5 s sub-windows (1 "
       "for a fixed lag; about 0.3 for independent joints)"},
      {"wave_time_s", wave_time, 60.0, true,
       "time in those modes whose neighbours keep their lag (locking 0.7 or more): a wave, "
       "standing or travelling"},
      {"wave_leading_share_excess", excess, 0.08, true,
       "in those wave modes, weighted by length: the median window's share of the joints' "
       "variance carried by the first two principal components, minus the same for the joints "
       "each shifted in time (their spectra kept, their coupling gone)"},
      {"travel_m", largest_distance_from_start(pose), 0.8, true,
       "largest distance of the middle segment from its start: the body travels (learning off, "
       "with the same motor noise, 0.07 to 0.22 m in 10 minutes; with noise as strong as the "
       "learnt motion, 0.3 to 0.55 m)"},
      {"third_model_direction_learnt_at_step", learnt, 0.5 * step.back(), false,
       "first step at which A's third singular value exceeds 0.4 (the whole run when never): "
       "the model has learnt a third direction of the body's response; against babbling, "
       "learning off with the same motor noise"}};
}

}  // namespace

SnakeModes snake_modes(const std::string& dir, int axes) {
  const RecordTable sensors = RecordTable::load(dir + "/sensors.csv");
  require_rows(sensors, 3000, "sensors.csv");
  const int n = columns_with_prefix(sensors, "x");
  if (n < 2 || axes < 1 || axes >= n) {
    throw std::runtime_error(dir +
                             ": a snake's records need 2 joints or more (and --joint-axes "
                             "below their count)");
  }
  SnakeModes s;
  s.t = sensors.column("t");
  s.x.resize(static_cast<Eigen::Index>(sensors.rows()), n);
  for (int k = 0; k < n; ++k) {
    const auto& c = sensors.column("x" + std::to_string(k));
    for (std::size_t i = 0; i < c.size(); ++i) s.x(static_cast<Eigen::Index>(i), k) = c[i];
  }
  JointModeOptions options;
  options.stride = axes;
  s.modes = joint_modes(s.t, s.x, options);
  for (std::size_t i = 0; i < s.modes.size(); ++i) {
    const auto& m = s.modes[i];
    if (m.duration_s() < kHeldMode_s || m.band_share < kOscillating) continue;
    s.held.push_back(i);
    if (m.median_phase_locking() < kLocked) continue;
    s.waves.push_back(i);
    if (s.longest_wave < 0 ||
        m.duration_s() > s.modes[static_cast<std::size_t>(s.longest_wave)].duration_s()) {
      s.longest_wave = static_cast<int>(i);
    }
  }
  return s;
}

std::vector<Measure> snake_measures(const SnakeModes& s) {
  const auto leading = [](const JointMode& m) { return m.window_leading_share; };
  const auto independent = [](const JointMode& m) { return m.independent_leading_share; };
  const auto peak = [](const JointMode& m) { return m.peak_share; };
  const auto run = variance_shares(s.x);
  return {
      {"wave_leading_share", length_weighted(s, s.waves, leading),
       "in the wave modes, weighted by length: the median 10 s window's share of the joints' "
       "variance carried by the first two principal components (the issue's \"first two over "
       "70 %\"; 0 without a wave mode)"},
      {"wave_independent_leading_share", length_weighted(s, s.waves, independent),
       "the same for the joints each shifted in time (their spectra kept, their coupling gone): "
       "what slow joints give by chance"},
      {"wave_peak_power_share", length_weighted(s, s.waves, peak),
       "in the wave modes, weighted by length: the joints' power within 0.15 Hz of the mode's "
       "dominant frequency over all their power above DC (how much of the motion the locked "
       "oscillation carries; the rest is slow posture and other frequencies)"},
      {"held_peak_power_share", length_weighted(s, s.held, peak),
       "the same over every held mode that oscillates"},
      {"run_leading_share", run.size() >= 2 ? run[0] + run[1] : 0.0,
       "the first two principal components' share of the joints' variance over the whole run"}};
}

std::vector<std::string> experiment_ids() {
  return {"wheeled-deprivation", "wheeled-wandering",      "sphere-axis-flat",   "sphere-ir-flat",
          "sphere-axis-basin",   "snake-collective-modes", "snake-twenty-joints"};
}

bool is_snake_experiment(const std::string& id) {
  return id == "snake-collective-modes" || id == "snake-twenty-joints";
}

std::vector<Signature> experiment_signatures(const std::string& id, const std::string& dir,
                                             const SignatureOptions& o,
                                             std::vector<EpisodeSpan>* episodes,
                                             std::vector<Measure>* measures) {
  if (o.frozen_episode_start_s >= 0 && id != "sphere-axis-basin") {
    throw std::runtime_error("a frozen episode applies to sphere-axis-basin only");
  }
  if (o.frozen_episode_start_s >= 0 && !(o.frozen_episode_end_s > o.frozen_episode_start_s)) {
    throw std::runtime_error("a frozen episode needs its end after its start");
  }
  if (id == "wheeled-deprivation") return deprivation(dir, o);
  if (id == "wheeled-wandering") return wandering(dir);
  if (id == "sphere-axis-flat") return rolling(dir);
  if (id == "sphere-ir-flat") return infrared(dir);
  if (is_snake_experiment(id)) return collective_modes(dir, o, measures);
  if (id == "sphere-axis-basin") {
    std::vector<EpisodeSpan> found;
    auto signatures = basin(dir, o, found);
    if (episodes != nullptr) *episodes = std::move(found);
    return signatures;
  }
  throw std::runtime_error("no signatures for experiment '" + id + "'");
}

}  // namespace hk::monitor
