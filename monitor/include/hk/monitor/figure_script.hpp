// SPDX-License-Identifier: Apache-2.0
#pragma once
// The gnuplot script that renders one robot's figures (PNG with pngcairo, and SVG) from its CSV
// logs (robot_records.hpp), in the style of the paper's figures (spectrograms: low energy dark on
// the perceptually uniform viridis map, one colour scale across a figure's panels, a labelled
// colour bar):
//   spectrogram_motors.png   STFT of each y_j over time, log10 power (Fig. 2)
//   spectrogram_sensors.png  STFT of each x_i over time (Fig. 3, 4, 5)
//   det_A.png                det A and the singular-value ratio of A over time (Fig. 5)
//   model_controller.png     the entries of A and of C, the motor values y (with two motors also
//                            the steering y0 - y1), over time, the switches of controller
//                            learning marked (Fig. 1)
//   trajectory.png           the robot's path in the ground plane, from hk/pose
// The script is fixed text: nothing received is ever pasted into it. It runs in the robot's
// records folder as `gnuplot -c figures.gp ARG1 ... ARG9` (figure_arguments()); the robot's name
// reaches gnuplot only as the string value ARG1, used as a title, never as a macro or a command.
// Only figures whose inputs have data are made (gnuplot stops a script at its first error).

#include <string>
#include <vector>

namespace hk::monitor {

struct FigureInputs {
  std::string dir;    // where the CSV files are and the PNGs go
  std::string robot;  // title prefix
  int sensors = 0, motors = 0;
  bool sensor_spectra = false, motor_spectra = false, state = false, pose = false,
       motor_values = false;
  int max_entries = 16;  // at most this many entries of A and of C are drawn
  bool svg = false;      // also SVG files (at the end of a run: they take longer)
  // What the channels measure, for the panels' titles: one of channel_name_sets() (the plant's
  // sensor sets), or "" for plain x0.., y0..
  std::string channel_names;
};

// "wheel", "axis", "vertical", "ir": the channel name sets the script knows.
const std::vector<std::string>& channel_name_sets();

// The script text (the same for every robot and every call).
const std::string& figure_script();

// The gnuplot lines every figure script of ours starts with (figure_script(), Fig. 5's): the
// channel titles sensor_name(c) and motor_name(c) for the set in gnuplot's variable `names` (set
// it first), and the viridis palette. Fixed text.
const std::string& figure_style();

// ARG1 .. ARG9 of the script: robot, n, m, then 0/1 for the sensor spectra, motor spectra, state,
// motor values and pose figures, then "MAX_ENTRIES FORMAT NAMES": max_entries, svg (SVG files
// too) or png, and the channel name set (a word of channel_name_sets(), or - for none; any other
// value is sent as -).
std::vector<std::string> figure_arguments(const FigureInputs& in);

}  // namespace hk::monitor
