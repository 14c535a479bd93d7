// SPDX-License-Identifier: Apache-2.0
// hk-signatures: the measured signatures of one of the paper's experiments from hk-monitor's
// records of a robot; writes summary.json ({"id", "holds", "signatures": [{"name", "value",
// "threshold", "holds", ...}], and for sphere-axis-basin "episodes": [{"start_s", "end_s",
// "laps", "start_seq", "det_A_fall", "det_A_recovery", "recovery_window"}], for the snakes
// "measures": [{"name", "value", "meaning"}], numbers reported with no threshold) and prints a
// table; with --figures Fig. 5 (sphere-axis-basin) or the snake's figure (snake-collective-modes).
// Exit status 0 when every signature holds, 1 when one does not, 2 on bad records or a bad command
// line.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>
#include "bounds.h"
#include "hk/common/command_line.hpp"
#include "hk/common/finite_validators.hpp"

#include "hk/common/atomic_file.hpp"
#include "hk/monitor/basin_figure.hpp"
#include "hk/monitor/experiment_signatures.hpp"
#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/snake_figure.hpp"

int main(int argc, char** argv) {
  std::string id, records, summary;
  hk::monitor::SignatureOptions options;
  CLI::App app{"hk-signatures: checks an experiment's signatures in hk-monitor's records.",
               "hk-signatures"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  app.add_option("--id", id, "experiment id")
      ->required()
      ->check(CLI::IsMember(hk::monitor::experiment_ids()));
  app.add_option("--records", records, "the robot's record directory (OUT/ROBOT of hk-monitor)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--summary", summary, "write summary.json here");
  app.add_option("--switch-step", options.switch_step,
                 "wheeled-deprivation: the step at which controller learning is switched on")
      ->check(hk::common::FiniteRange(0.0, 1e9))
      ->capture_default_str();
  app.add_option("--joint-axes", options.joint_axes,
                 "the snakes (snake-collective-modes, snake-twenty-joints): axes per joint (the "
                 "plant's --snake-axes): neighbouring joints' same axis are this many sensors "
                 "apart")
      ->capture_default_str()
      ->check(hk::common::FiniteRange(1, 2));
  bool figures = false;
  app.add_flag("--figures", figures,
               "sphere-axis-basin: also draw Fig. 5 (det A above the sensor spectra, the "
               "circulation episodes marked) as fig5.png and fig5.svg in the records folder; "
               "the snakes: the joint angles as an image, the PCA spectrum and the path as "
               "snake.png and snake.svg");
  std::vector<double> frozen;
  app.add_option("--frozen-episode", frozen,
                 "sphere-axis-basin, the frozen-C control: START,END (s) of the episode of the "
                 "same seed's run at whose start controller learning was switched off; det A is "
                 "measured over those times")
      ->delimiter(',')
      ->expected(2)
      ->check(hk::common::FiniteRange(0.0, 1e7));
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;
  if (!frozen.empty()) {
    if (!std::isfinite(frozen[0]) || !std::isfinite(frozen[1]) || !(frozen[1] > frozen[0])) {
      std::fprintf(stderr, "hk-signatures: --frozen-episode needs finite START < END\n");
      return 2;
    }
    options.frozen_episode_start_s = frozen[0];
    options.frozen_episode_end_s = frozen[1];
  }
  try {
    std::vector<hk::monitor::EpisodeSpan> episodes;
    std::vector<hk::monitor::Measure> measures;
    const auto signatures =
        hk::monitor::experiment_signatures(id, records, options, &episodes, &measures);
    bool holds = true;
    nlohmann::json list = nlohmann::json::array();
    for (const auto& s : signatures) {
      holds = holds && s.holds();
      list.push_back({{"name", s.name},
                      {"value", s.value},
                      {"threshold", s.threshold},
                      {"holds", s.holds()},
                      {"comparison", s.above ? "value > threshold" : "value < threshold"},
                      {"meaning", s.meaning}});
      std::printf("%-28s %12.4g %s %-10.4g %s\n", s.name.c_str(), s.value, s.above ? ">" : "<",
                  s.threshold, s.holds() ? "holds" : "DOES NOT HOLD");
    }
    nlohmann::json out = {{"id", id}, {"holds", holds}, {"signatures", list}};
    if (id == "sphere-axis-basin") {
      out["episodes"] = nlohmann::json::array();
      if (figures) {
        hk::monitor::write_episodes_csv(records, episodes);
        hk::monitor::FigureRenderer renderer("hk-signatures");
        const bool drawn = renderer.render_script(
                               records, "fig5.gp", hk::monitor::basin_figure_script(),
                               hk::monitor::basin_figure_arguments(id, true, episodes.size())) &&
                           renderer.finish();
        std::printf("Fig. 5: %s\n", drawn ? (records + "/fig5.png").c_str() : "not drawn");
      }
      for (const auto& e : episodes) {
        out["episodes"].push_back({{"start_s", e.start_s},
                                   {"end_s", e.end_s},
                                   {"laps", e.laps},
                                   {"start_seq", e.start_seq},
                                   {"det_A_fall", e.fall},
                                   {"det_A_recovery", e.recovery},
                                   {"recovery_window", e.recovery_window},
                                   {"axis_fixity", e.axis_fixity}});
      }
    }
    if (hk::monitor::is_snake_experiment(id)) {
      out["measures"] = nlohmann::json::array();
      for (const auto& m : measures) {
        out["measures"].push_back({{"name", m.name}, {"value", m.value}, {"meaning", m.meaning}});
        std::printf("%-28s %12.4g (reported)\n", m.name.c_str(), m.value);
      }
      if (figures) {
        const hk::monitor::SnakeModes modes = hk::monitor::snake_modes(records, options.joint_axes);
        hk::monitor::write_snake_figure_data(records, modes);
        hk::monitor::FigureRenderer renderer("hk-signatures");
        const bool drawn =
            renderer.render_script(records, "snake.gp", hk::monitor::snake_figure_script(),
                                   hk::monitor::snake_figure_arguments(id, true, modes)) &&
            renderer.finish();
        std::printf("snake figure: %s\n", drawn ? (records + "/snake.png").c_str() : "not drawn");
      }
    }
    if (!summary.empty()) hk::common::write_file_atomically(summary, out.dump(2) + "\n");
    std::printf("%s: %s\n", id.c_str(),
                holds ? "every signature holds" : "not every signature holds");
    return holds ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-signatures: %s\n", e.what());
    return 2;
  }
}
