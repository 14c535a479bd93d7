// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fig. 5 of the paper for a basin run (sphere-axis-basin): |det A| over time above the STFT of
// the three sensors (the scenario's vertical sensors: the projections of the body's x, y and z
// axes on the world's vertical; titled so), each circulation episode (circulation_laps.hpp) shaded
// on det A and framed on the spectra. hk-signatures --figures writes the episodes as episodes.csv
// (a '#' header line, then start_s,end_s,laps per episode) into the robot's records folder and runs
// this fixed script there: `gnuplot -c fig5.gp ROBOT FORMATS EPISODES` (FORMATS png or svg: PNG,
// and SVG too; EPISODES the row count). Like figure_script.hpp it is fixed text: nothing received
// is pasted into it, the robot's name is only a title string. Writes fig5.png (and fig5.svg), its
// log fig5.log.

#include <string>
#include <vector>

#include "hk/monitor/experiment_signatures.hpp"

namespace hk::monitor {

const std::string& basin_figure_script();

// Writes DIR/episodes.csv (atomically). Throws std::runtime_error when it cannot.
void write_episodes_csv(const std::string& dir, const std::vector<EpisodeSpan>& episodes);

// ARG1 .. ARG3 of the script.
std::vector<std::string> basin_figure_arguments(const std::string& robot, bool svg,
                                                std::size_t episodes);

}  // namespace hk::monitor
