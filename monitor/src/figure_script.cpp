// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/figure_script.hpp"

#include <algorithm>

namespace hk::monitor {

const std::string& figure_style() {
  static const std::string style =
      R"gp(# The figures' style: what the channels of set `names` measure, and the spectrogram palette.
array wheel_x[2] = ['x0: left wheel velocity', 'x1: right wheel velocity']
array wheel_y[2] = ['y0: left wheel target velocity', 'y1: right wheel target velocity']
array axis_x[3] = ['x0: body z axis, world x', 'x1: body z axis, world y', 'x2: body z axis, world z']
array vertical_x[3] = ['x0: body x axis on the vertical', 'x1: body y axis on the vertical', 'x2: body z axis on the vertical']
array ir_x[6] = ['x0: IR +x', 'x1: IR -x', 'x2: IR +y', 'x3: IR -y', 'x4: IR +z', 'x5: IR -z']
array sphere_y[3] = ['y0: mass on the body x axis', 'y1: mass on the body y axis', 'y2: mass on the body z axis']
sensor_name(c) = names eq 'joint' ? sprintf('x%d: joint angle', c) : names eq 'wheel' && c < 2 ? wheel_x[c + 1] : names eq 'axis' && c < 3 ? axis_x[c + 1] : names eq 'vertical' && c < 3 ? vertical_x[c + 1] : names eq 'ir' && c < 6 ? ir_x[c + 1] : sprintf('x%d', c)
motor_name(c) = names eq 'joint' ? sprintf('y%d: joint target', c) : names eq 'wheel' && c < 2 ? wheel_y[c + 1] : (names eq 'axis' || names eq 'vertical' || names eq 'ir') && c < 3 ? sphere_y[c + 1] : sprintf('y%d', c)
# Spectrograms: low energy dark, a perceptually uniform map (viridis), one scale for every panel
# of a figure (the strongest bin of its channels and six decades below), a labelled colour bar.
set palette defined (0 '#440154', 1 '#472c7a', 2 '#3b518b', 3 '#2c718e', 4 '#21908d', 5 '#27ad81', 6 '#5cc863', 7 '#aadc32', 8 '#fde725')
)gp";
  return style;
}

const std::string& figure_script() {
  static const std::string script =
      R"gp(# hk-monitor figures: a fixed script, run in a robot's records folder: each figure as PNG, and as
# SVG too when ARG9 is 'MAX_ENTRIES svg NAMES' (gnuplot -c takes nine arguments); NAMES is the
# channel name set (wheel, axis, vertical, ir, joint) or -.
# gnuplot -c figures.gp ROBOT N M SENSOR_SPECTRA MOTOR_SPECTRA STATE MOTOR_VALUES POSE MAX_ENTRIES
robot = ARG1
n = int(ARG2)
m = int(ARG3)
sensor_spectra = int(ARG4)
motor_spectra = int(ARG5)
state = int(ARG6)
motor_values = int(ARG7)
pose = int(ARG8)
max_entries = int(word(ARG9, 1))
formats = word(ARG9, 2) eq 'svg' ? 'png svg' : 'png'
names = word(ARG9, 3)
)gp" + figure_style() +
      R"gp(k = n < m ? n : m
a_first = 8 + k
c_first = a_first + n * m
entries = max_entries < n * m ? max_entries : n * m
set datafile separator ','
set key outside right
do for [fmt in formats] {
do for [pass = 1:2] {
  if ((pass == 1 && motor_spectra) || (pass == 2 && sensor_spectra)) {
    kind = pass == 1 ? 'y' : 'x'
    what = pass == 1 ? 'motors' : 'sensors'
    channels = pass == 1 ? m : n
    top = -300
    do for [c = 0:channels - 1] {
      stats sprintf('spectrogram_%s%d.csv', kind, c) using (log10($3 + 1e-12)) nooutput
      if (STATS_max > top) { top = STATS_max }
    }
    height = 220 * channels < 300 ? 300 : 220 * channels
    if (fmt eq 'png') { set terminal pngcairo size 1200, height noenhanced } else { set terminal svg size 1200, height noenhanced }
    set output 'spectrogram_' . what . '.' . fmt
    set multiplot layout channels, 1 title robot . ': STFT of the ' . what
    set view map
    unset key
    set ylabel 'Hz'
    set cbrange [top - 6:top]
    set cblabel 'log10 power'
    do for [c = 0:channels - 1] {
      set title pass == 1 ? motor_name(c) : sensor_name(c)
      if (c == channels - 1) { set xlabel 'time (s)' } else { unset xlabel }
      splot sprintf('spectrogram_%s%d.csv', kind, c) using 1:2:(log10($3 + 1e-12)) with pm3d
    }
    unset multiplot
    unset view
    set view 60,30
    set autoscale cb
    unset cblabel
    unset xlabel
    unset ylabel
  }
}
set key outside right
if (state) {
  if (fmt eq 'png') { set terminal pngcairo size 1200,500 noenhanced } else { set terminal svg size 1200,500 noenhanced }
  set output 'det_A.' . fmt
  set title robot . ': det A and the singular-value ratio of A'
  set xlabel 'time (s)'
  set key top right inside
  plot 'state.csv' using 3:6 with lines title 'det A', '' using 3:7 with lines title 'smallest / largest singular value'
}
if (state || motor_values) {
  panels = (state ? 2 : 0) + (motor_values ? 1 : 0)
  if (fmt eq 'png') { set terminal pngcairo size 1200, 300 * panels noenhanced } else { set terminal svg size 1200, 300 * panels noenhanced }
  set output 'model_controller.' . fmt
  set multiplot layout panels, 1 title robot . ': model A, controller C and motor values'
  set key outside right
  unset xlabel
  if (state) {
    # The switches of controller learning (Fig. 1's step 4550; a frozen C): a dashed line on every
    # panel where learn_controller first turns on after the first record, and where it then
    # first turns off; named on the first panel.
    learn = c_first + n * m + m + n
    stats 'state.csv' using 3 nooutput
    first_t = STATS_min
    stats 'state.csv' using (column(learn) > 0.5 ? $3 : 1e30) nooutput
    on_t = STATS_min
    stats 'state.csv' using (column(learn) < 0.5 && $3 > on_t ? $3 : 1e30) nooutput
    off_t = STATS_min
    if (on_t > first_t && on_t < 1e29) {
      set arrow 1 from on_t, graph 0 to on_t, graph 1 nohead dt 2 lc rgb 'black'
      set label 1 'controller learning on' at on_t, graph 0.92 offset 0.5, 0 front
    }
    if (off_t < 1e29) {
      set arrow 2 from off_t, graph 0 to off_t, graph 1 nohead dt 3 lc rgb 'black'
      set label 2 'controller learning off' at off_t, graph 0.80 offset 0.5, 0 front
    }
    set title 'entries of A'
    plot for [i = a_first:a_first + entries - 1] 'state.csv' using 3:i with lines title columnheader(i)
    unset label 1
    unset label 2
    set title 'entries of C'
    plot for [i = c_first:c_first + entries - 1] 'state.csv' using 3:i with lines title columnheader(i)
  }
  if (motor_values) {
    set title m == 2 ? 'motor values y and the steering y0 - y1' : 'motor values y'
    set xlabel 'time (s)'
    if (m == 2) {
      plot for [i = 3:4] 'motors.csv' using 2:i with lines title columnheader(i), '' using 2:($3 - $4) with lines title 'y0 - y1'
    } else {
      plot for [i = 3:2 + m] 'motors.csv' using 2:i with lines title columnheader(i)
    }
  }
  unset multiplot
  unset arrow 1
  unset arrow 2
}
if (pose) {
  if (fmt eq 'png') { set terminal pngcairo size 800,800 noenhanced } else { set terminal svg size 800,800 noenhanced }
  set output 'trajectory.' . fmt
  set title robot . ': path in the ground plane'
  set size ratio -1
  set xlabel 'x (m)'
  set ylabel 'y (m)'
  unset key
  plot 'pose.csv' using 3:4 with lines
  set size noratio
  unset ylabel
}
}
unset output
)gp";
  return script;
}

const std::vector<std::string>& channel_name_sets() {
  static const std::vector<std::string> sets = {"wheel", "axis", "vertical", "ir", "joint"};
  return sets;
}

std::vector<std::string> figure_arguments(const FigureInputs& in) {
  const auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
  const auto& sets = channel_name_sets();
  const std::string names =
      std::find(sets.begin(), sets.end(), in.channel_names) != sets.end() ? in.channel_names : "-";
  return {in.robot,
          std::to_string(in.sensors),
          std::to_string(in.motors),
          flag(in.sensor_spectra),
          flag(in.motor_spectra),
          flag(in.state),
          flag(in.motor_values),
          flag(in.pose),
          std::to_string(in.max_entries) + (in.svg ? " svg " : " png ") + names};
}

}  // namespace hk::monitor
