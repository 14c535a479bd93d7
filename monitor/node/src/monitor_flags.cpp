// SPDX-License-Identifier: Apache-2.0
#include "hk/node/monitor_flags.hpp"

#include <cstdio>

#include "hk/common/finite_validators.hpp"
#include "hk/monitor/figure_script.hpp"

namespace hk::node {

void add_analysis_flags(CLI::App& app, hk::monitor::AnalysisSettings& analysis, double& max_hz) {
  app.add_option("--sensor-window", analysis.sensors.window_s,
                 "STFT window of the sensor channels, seconds (the paper: 10 for IR sensors)")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--sensor-hop", analysis.sensors.hop_s, "STFT hop of the sensor channels, s")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--motor-window", analysis.motors.window_s,
                 "STFT window of the motor channels, seconds (the paper: 2)")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--motor-hop", analysis.motors.hop_s,
                 "STFT hop of the motor channels, s (the paper: 0.5)")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--rate", analysis.fallback_sample_rate_hz,
                 "sample rate until two sensor frames give it from their simulated time, Hz")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
  app.add_option("--channel-names", analysis.channel_names,
                 "what the channels measure, for the figures' titles: the plant's sensor set "
                 "(wheel, axis, vertical or ir); x0.. and y0.. without it")
      ->check(CLI::IsMember(hk::monitor::channel_name_sets()));
  app.add_option("--max-hz", max_hz, "highest frequency written to the spectrogram files")
      ->check(hk::common::FinitePositive())
      ->capture_default_str();
}

std::string analysis_problem(const hk::monitor::AnalysisSettings& analysis) {
  for (const auto* s : {&analysis.sensors, &analysis.motors}) {
    if (s->hop_s > s->window_s) {
      char text[120];
      std::snprintf(text, sizeof text, "a hop (%g s) longer than its window (%g s)", s->hop_s,
                    s->window_s);
      return text;
    }
  }
  return "";
}

}  // namespace hk::node
