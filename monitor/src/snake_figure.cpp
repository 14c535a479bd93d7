// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/snake_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "hk/common/atomic_file.hpp"
#include "hk/monitor/figure_script.hpp"

namespace hk::monitor {
namespace {

constexpr double kAmplitudeWindow_s = 2.0;  // the whole-run image: each joint's RMS per window
constexpr double kZoom_s = 20.0;

// Each joint's RMS angle (its mean removed) over consecutive windows of `rows` frames, as
// "t,k,rms" at the window's middle, grouped by t, a blank line after each group.
std::string amplitude_text(const SnakeModes& s, std::size_t rows) {
  std::string text = "# t,joint,rms\n";
  char line[80];
  const auto n = static_cast<Eigen::Index>(rows);
  for (Eigen::Index from = 0; n > 1 && from + n <= s.x.rows(); from += n) {
    const Eigen::MatrixXd block = s.x.middleRows(from, n);
    const Eigen::MatrixXd centred = block.rowwise() - block.colwise().mean();
    const double t = s.t[static_cast<std::size_t>(from + n / 2)];
    for (Eigen::Index k = 0; k < s.x.cols(); ++k) {
      std::snprintf(line, sizeof line, "%.3f,%d,%.4f\n", t, static_cast<int>(k),
                    std::sqrt(centred.col(k).squaredNorm() / static_cast<double>(n)));
      text += line;
    }
    text += '\n';
  }
  return text;
}

// Rows [from, to) of x every `stride` as "t,k,x" grouped by t, a blank line after each group.
std::string image_text(const SnakeModes& s, std::size_t from, std::size_t to, std::size_t stride) {
  std::string text = "# t,joint,angle\n";
  char line[80];
  for (std::size_t i = from; i < to; i += stride) {
    for (Eigen::Index k = 0; k < s.x.cols(); ++k) {
      std::snprintf(line, sizeof line, "%.3f,%d,%.4f\n", s.t[i], static_cast<int>(k),
                    s.x(static_cast<Eigen::Index>(i), k));
      text += line;
    }
    text += '\n';
  }
  return text;
}

}  // namespace

const std::string& snake_figure_script() {
  static const std::string script =
      R"gp(# The snake's figure (hk-signatures): gnuplot -c snake.gp ROBOT FORMATS WAVE_START WAVE_END JOINTS MODES
robot = ARG1
formats = ARG2 eq 'svg' ? 'png svg' : 'png'
wave_start = real(ARG3)
wave_end = real(ARG4)
n = int(ARG5)
modes = int(ARG6)
set datafile separator ','
names = 'joint'
)gp" + figure_style() +
      R"gp(stats 'joint_image.csv' using 1 nooutput
t_end = STATS_max
stats 'joint_zoom.csv' using 1 nooutput
zoom_from = STATS_min
zoom_to = STATS_max
wave_text = wave_start < 0 ? 'no wave mode' : sprintf('longest wave mode %.0f-%.0f s', wave_start, wave_end)
do for [fmt in formats] {
  if (fmt eq 'png') { set terminal pngcairo size 1200,1100 noenhanced } else { set terminal svg size 1200,1100 noenhanced }
  set output 'snake.' . fmt
  set multiplot title robot . ': joint angles, principal components and path; ' . wave_text
  unset key
  set palette defined (0 '#ffffff', 0.5 '#fdae61', 1 '#7f0000')
  set cbrange [0:0.6]
  set cblabel 'RMS angle (rad)'
  set ylabel 'joint'
  set xlabel 'time (s)'
  set origin 0, 0.66
  set size 1, 0.31
  set title sprintf('(a) each joint''s RMS angle per 2 s; wave modes above (%d: held 30 s, oscillating, neighbours locked), the longest framed', modes)
  set xrange [0:t_end]
  set yrange [-0.5:n + 0.5]
  if (wave_start >= 0) {
    set object 1 rect from wave_start, -0.5 to wave_end, n - 0.5 front fillstyle empty border lc rgb 'black' lw 2
  }
  if (modes > 0) {
    plot 'joint_image.csv' using 1:2:3 with image, \
         'joint_modes.csv' using 1:(n - 0.1):($2 - $1):(0) with vectors nohead lw 5 lc rgb '#3b518b'
  } else {
    plot 'joint_image.csv' using 1:2:3 with image
  }
  unset object 1
  set palette defined (-1 '#2166ac', -0.5 '#92c5de', 0 '#f7f7f7', 0.5 '#f4a582', 1 '#b2182b')
  set cbrange [-1:1]
  set cblabel 'angle (rad)'
  set origin 0, 0.34
  set size 1, 0.31
  set title '(b) the joint angles, 20 s of the longest wave mode at the full frame rate'
  set xrange [zoom_from:zoom_to]
  set yrange [-0.5:n - 0.5]
  plot 'joint_zoom.csv' using 1:2:3 with image
  unset colorbox
  set origin 0, 0
  set size 0.34, 0.33
  set title '(c) PCA spectrum of the joints'' angles'
  set key top right
  set xlabel 'principal component'
  set ylabel 'share'
  set xrange [0.5:n + 0.5]
  set yrange [0:1]
  set style fill solid 0.6
  set boxwidth 0.4
  plot 'joint_pca.csv' using ($1 - 0.2):2 with boxes lc rgb '#b2182b' title 'longest wave mode', \
       '' using ($1 + 0.2):3 with boxes lc rgb '#3b518b' title 'whole run', \
       1.0 / n with lines dashtype 2 lc rgb 'black' title 'independent joints 1/n'
  set origin 0.33, 0
  set size 0.34, 0.33
  set title '(d) lags along the chain, longest wave mode'
  set xlabel 'joint k'
  set ylabel 'lag of k behind k - 1 (rad, red)'
  set xrange [-0.5:n - 0.5]
  set yrange [-pi:pi]
  set ytics ('-pi' -pi, '-pi/2' -pi/2, '0' 0, 'pi/2' pi/2, 'pi' pi) nomirror
  set y2label 'locking with joint k - 1 (grey)'
  set y2range [0:1]
  set y2tics 0.25
  unset key
  if (wave_start >= 0) {
    plot 'joint_lags.csv' using 1:3 axes x1y2 with boxes lc rgb '#cccccc' notitle, \
         '' using 1:2 with points pt 7 ps 1.2 lc rgb '#b2182b' notitle
  } else {
    set label 9 'no wave mode' at graph 0.5, 0.5 center
    plot 0 with lines lc rgb '#cccccc' notitle
    unset label 9
  }
  unset y2label
  unset y2tics
  set ytics autofreq mirror
  set origin 0.66, 0
  set size 0.34, 0.33
  set title '(e) path of the middle segment'
  unset key
  set xlabel 'x (m)'
  set ylabel 'y (m)'
  set autoscale xy
  plot 'pose.csv' using 3:4 with lines lc rgb '#888888', \
       '' using ($2 >= wave_start && $2 <= wave_end ? $3 : NaN):4 with lines lw 3 lc rgb '#b2182b'
  unset multiplot
  set colorbox
}
unset output
)gp";
  return script;
}

void write_snake_figure_data(const std::string& dir, const SnakeModes& s) {
  const std::size_t frames = s.t.size();
  const double rate_hz =
      frames > 1 ? static_cast<double>(frames - 1) / (s.t.back() - s.t.front()) : 1;
  hk::common::write_file_atomically(
      dir + "/joint_image.csv",
      amplitude_text(s, static_cast<std::size_t>(std::lround(kAmplitudeWindow_s * rate_hz))));
  const auto zoom = static_cast<std::size_t>(kZoom_s * rate_hz);
  std::size_t from = frames > zoom ? frames - zoom : 0;
  if (s.longest_wave >= 0) {
    const JointMode& w = s.modes[static_cast<std::size_t>(s.longest_wave)];
    const double middle = 0.5 * (w.start_s + w.end_s) - 0.5 * kZoom_s;
    from = static_cast<std::size_t>(
        std::lower_bound(s.t.begin(), s.t.end(), std::max(s.t.front(), middle)) - s.t.begin());
    from = std::min(from, frames > zoom ? frames - zoom : 0);
  }
  hk::common::write_file_atomically(dir + "/joint_zoom.csv",
                                    image_text(s, from, std::min(frames, from + zoom), 1));
  const std::vector<double> run = variance_shares(s.x);
  std::string pca = "# component,wave_mode_share,whole_run_share\n";
  char line[96];
  for (std::size_t k = 0; k < run.size(); ++k) {
    const double wave = s.longest_wave >= 0
                            ? s.modes[static_cast<std::size_t>(s.longest_wave)].variance_shares[k]
                            : 0.0;
    std::snprintf(line, sizeof line, "%zu,%.6f,%.6f\n", k + 1, wave, run[k]);
    pca += line;
  }
  hk::common::write_file_atomically(dir + "/joint_pca.csv", pca);
  std::string modes = "# start_s,end_s,phase_locking\n";
  for (std::size_t i : s.waves) {
    const JointMode& m = s.modes[i];
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.4f\n", m.start_s, m.end_s,
                  m.median_phase_locking());
    modes += line;
  }
  hk::common::write_file_atomically(dir + "/joint_modes.csv", modes);
  // The longest wave mode's lags along the chain: joint k + stride behind joint k by lag_k (rad,
  // in (-pi, pi]; > 0: k leads), with their locking. A wave travelling along the body keeps one
  // lag, a standing one 0 or pi. The lags are not summed into a phase: near pi their sign, and so
  // a sum's slope, is not resolved.
  std::string lags = "# joint,lag_behind_previous_rad,locking_with_previous\n";
  if (s.longest_wave >= 0) {
    const JointMode& w = s.modes[static_cast<std::size_t>(s.longest_wave)];
    const std::size_t n = static_cast<std::size_t>(s.x.cols());
    const std::size_t stride = n - w.phase_lag_rad.size();
    for (std::size_t k = 0; k + stride < n; ++k) {
      std::snprintf(line, sizeof line, "%zu,%.4f,%.4f\n", k + stride, w.phase_lag_rad[k],
                    w.phase_locking[k]);
      lags += line;
    }
  }
  hk::common::write_file_atomically(dir + "/joint_lags.csv", lags);
}

std::vector<std::string> snake_figure_arguments(const std::string& robot, bool svg,
                                                const SnakeModes& s) {
  char start[32] = "-1", end[32] = "-1";
  if (s.longest_wave >= 0) {
    const JointMode& w = s.modes[static_cast<std::size_t>(s.longest_wave)];
    std::snprintf(start, sizeof start, "%.3f", w.start_s);
    std::snprintf(end, sizeof end, "%.3f", w.end_s);
  }
  return {robot, svg ? "svg" : "png",        start,
          end,   std::to_string(s.x.cols()), std::to_string(s.waves.size())};
}

}  // namespace hk::monitor
