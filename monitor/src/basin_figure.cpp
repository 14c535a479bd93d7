// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/basin_figure.hpp"

#include <cstdio>

#include "hk/common/atomic_file.hpp"
#include "hk/monitor/figure_script.hpp"

namespace hk::monitor {

const std::string& basin_figure_script() {
  static const std::string script =
      R"gp(# Fig. 5 (hk-monitor's basin figure): gnuplot -c fig5.gp ROBOT FORMATS EPISODES
robot = ARG1
formats = ARG2 eq 'svg' ? 'png svg' : 'png'
episodes = int(ARG3)
set datafile separator ','
names = 'vertical'
)gp" + figure_style() +
      R"gp(array from[episodes > 0 ? episodes : 1]
array to[episodes > 0 ? episodes : 1]
do for [i = 1:episodes] {
  stats 'episodes.csv' every ::i-1::i-1 using 1:2 nooutput
  from[i] = STATS_min_x
  to[i] = STATS_min_y
}
top = -300
do for [c = 0:2] {
  stats sprintf('spectrogram_x%d.csv', c) using (log10($3 + 1e-12)) nooutput
  if (STATS_max > top) { top = STATS_max }
}
stats 'state.csv' using 3 nooutput
t_end = STATS_max
do for [fmt in formats] {
  if (fmt eq 'png') { set terminal pngcairo size 1200,1100 noenhanced } else { set terminal svg size 1200,1100 noenhanced }
  set output 'fig5.' . fmt
  set multiplot layout 4, 1 title robot . ': det A and the sensor spectra; circulation episodes marked (' . episodes . ')'
  set lmargin at screen 0.08
  set rmargin at screen 0.86
  set xrange [0:t_end]
  set title '(a) |det A|'
  set ylabel '|det A|'
  unset key
  do for [i = 1:episodes] {
    set object i rect from from[i], graph 0 to to[i], graph 1 back fillcolor rgb '#fdae61' fillstyle solid 0.5 noborder
  }
  plot 'state.csv' using 3:(abs($6)) with lines lc rgb '#3b518b'
  do for [i = 1:episodes] { unset object i }
  set view map
  set ylabel 'Hz'
  set cbrange [top - 6:top]
  set cblabel 'log10 power'
  do for [c = 0:2] {
    set title sprintf('(%s) STFT of %s', c == 0 ? 'b' : c == 1 ? 'c' : 'd', sensor_name(c))
    if (c == 2) { set xlabel 'time (s)' }
    do for [i = 1:episodes] {
      set object i rect from from[i], graph 0 to to[i], graph 1 front fillstyle empty border lc rgb 'white' lw 2 dashtype 2
    }
    splot sprintf('spectrogram_x%d.csv', c) using 1:2:(log10($3 + 1e-12)) with pm3d
    do for [i = 1:episodes] { unset object i }
  }
  unset multiplot
  unset view
  unset xlabel
  unset cblabel
  set autoscale cb
}
unset output
)gp";
  return script;
}

void write_episodes_csv(const std::string& dir, const std::vector<EpisodeSpan>& episodes) {
  std::string text = "# start_s,end_s,laps\n";
  char line[96];
  for (const auto& e : episodes) {
    std::snprintf(line, sizeof line, "%.6g,%.6g,%d\n", e.start_s, e.end_s, e.laps);
    text += line;
  }
  hk::common::write_file_atomically(dir + "/episodes.csv", text);
}

std::vector<std::string> basin_figure_arguments(const std::string& robot, bool svg,
                                                std::size_t episodes) {
  return {robot, svg ? "svg" : "png", std::to_string(episodes)};
}

}  // namespace hk::monitor
