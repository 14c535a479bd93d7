// SPDX-License-Identifier: Apache-2.0
#include "hk/node/monitor_flags.hpp"

#include <cstdio>

#include "bounds.h"
#include "hk/common/finite_validators.hpp"
#include "hk/monitor/figure_script.hpp"
#include "hk/monitor/robot_analysis.hpp"

namespace hk::node {

void add_analysis_flags(CLI::App& app, hk::monitor::AnalysisSettings& analysis, double& max_hz) {
  app.add_option("--sensor-window", analysis.sensors.window_s,
                 "STFT window of the sensor channels, seconds (the paper: 10 for IR sensors)")
      ->check(hk::common::FiniteRange(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--sensor-hop", analysis.sensors.hop_s, "STFT hop of the sensor channels, s")
      ->check(hk::common::FiniteRange(0.001, 600.0))
      ->capture_default_str();
  app.add_option("--motor-window", analysis.motors.window_s,
                 "STFT window of the motor channels, seconds (the paper: 2)")
      ->check(hk::common::FiniteRange(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--motor-hop", analysis.motors.hop_s,
                 "STFT hop of the motor channels, s (the paper: 0.5)")
      ->check(hk::common::FiniteRange(0.001, 600.0))
      ->capture_default_str();
  app.add_option("--rate", analysis.fallback_sample_rate_hz,
                 "sample rate until two sensor frames give it from their simulated time, Hz")
      ->check(hk::common::FiniteRange(hk::monitor::RobotAnalysis::kMinSampleRateHz,
                                      hk::monitor::RobotAnalysis::kMaxSampleRateHz))
      ->capture_default_str();
  app.add_option("--channel-names", analysis.channel_names,
                 "what the channels measure, for the figures' titles: the plant's sensor set "
                 "(wheel, axis, vertical or ir); x0.. and y0.. without it")
      ->check(CLI::IsMember(hk::monitor::channel_name_sets()));
  app.add_option("--max-hz", max_hz, "highest frequency written to the spectrogram files")
      ->check(hk::common::FiniteRange(0.001, 1e5))
      ->capture_default_str();
}

std::string analysis_problem(const hk::monitor::AnalysisSettings& analysis) {
  // A robot of the most channels the wire allows, at the rate until its frames give one.
  if (!hk::monitor::RobotAnalysis::within_budget(analysis, hk::SENSORS_MAX, hk::MOTORS_MAX,
                                                 analysis.fallback_sample_rate_hz)) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "windows of %g s (sensors) and %g s (motors) at %g Hz hold more than %g samples "
                  "for a robot of %d + %d channels",
                  analysis.sensors.window_s, analysis.motors.window_s,
                  analysis.fallback_sample_rate_hz, hk::monitor::RobotAnalysis::kMaxSpectrumSamples,
                  static_cast<int>(hk::SENSORS_MAX), static_cast<int>(hk::MOTORS_MAX));
    return text;
  }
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
