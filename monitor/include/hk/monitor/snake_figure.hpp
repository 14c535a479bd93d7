// SPDX-License-Identifier: Apache-2.0
#pragma once
// The snake's figure (snake-collective-modes, issue 16): (a) each joint's RMS angle per 2 s over
// the whole run (joints by time), the wave modes (SnakeModes::waves) marked and the longest
// framed; (b) the joint angles over 20 s of that mode at the full frame rate; (c) the PCA
// spectrum (each principal component's share of the joints' variance) of that mode beside the
// whole run's, with 1 / n; (d) that mode's lags along the chain (each joint's lag behind the one
// before it, in (-pi, pi]) and each neighbour pair's locking; (e) the path of the middle
// segment, that mode's stretch drawn thick.
// hk-signatures --figures writes its data into the robot's records folder (joint_image.csv,
// joint_zoom.csv, joint_pca.csv, joint_modes.csv, joint_lags.csv; write_snake_figure_data) and runs
// this fixed script there: `gnuplot -c snake.gp ROBOT FORMATS WAVE_START WAVE_END JOINTS WAVES`
// (FORMATS png or svg: PNG, and SVG too; WAVE_START < 0 when there is no wave mode). Like
// figure_script.hpp it is fixed text: nothing received is pasted into it, the robot's name is only
// a title string. Writes snake.png (and snake.svg), its log snake.log.

#include <string>
#include <vector>

#include "hk/monitor/experiment_signatures.hpp"

namespace hk::monitor {

const std::string& snake_figure_script();

// Writes the figure's CSV files into `dir` (atomically). Throws std::runtime_error when it cannot.
void write_snake_figure_data(const std::string& dir, const SnakeModes& s);

// ARG1 .. ARG6 of the script.
std::vector<std::string> snake_figure_arguments(const std::string& robot, bool svg,
                                                const SnakeModes& s);

}  // namespace hk::monitor
