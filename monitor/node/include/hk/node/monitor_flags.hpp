// SPDX-License-Identifier: Apache-2.0
#pragma once
// hk-monitor's analysis flags (CLI11), defined once: for the daemon and for hk-experiment, which
// reads a scenario's [monitor] table through them, so that both analyse with the same windows.

#include <string>

#include <CLI/CLI.hpp>

#include "hk/monitor/robot_analysis.hpp"

namespace hk::node {

// --sensor-window, --sensor-hop, --motor-window, --motor-hop, --rate, --max-hz.
void add_analysis_flags(CLI::App& app, hk::monitor::AnalysisSettings& analysis, double& max_hz);

// "" or what is wrong with the settings (a hop longer than its window).
std::string analysis_problem(const hk::monitor::AnalysisSettings& analysis);

}  // namespace hk::node
