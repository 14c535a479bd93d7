// SPDX-License-Identifier: Apache-2.0
// hk-experiment: one of the paper's experiments in one process, with no DDS: a scenario file ->
// ExperimentConfig (scenario_config.hpp, through the daemons' own flags) -> LockstepExperiment
// (experiment/include/hk/experiment/lockstep_experiment.hpp). It writes the records the
// distributed lockstep run writes (hk-monitor's OUT/ROBOT/*.csv), and the figures; the signatures
// are hk-signatures' (deploy/experiment.sh --offline runs both).

#include <chrono>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/command_line.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/monitor/figure_renderer.hpp"
#include "scenario_config.hpp"

int main(int argc, char** argv) {
  std::string scenario, stats_json;
  bool no_figures = false;
  hk::experiment::ExperimentConfig config;
  config.frames = 0;
  CLI::App app{
      "hk-experiment: runs a scenario's plant, controller and monitor libraries in one process, "
      "in lockstep, with no DDS; writes the records (and figures) the distributed run writes.",
      "hk-experiment"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  app.add_option("--scenario", scenario,
                 "the scenario file: [plant], [controller], [monitor], [[schedule]], [experiment]")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--robot", config.robot, "the robot's name: its records go to OUT/ROBOT/")
      ->check([](const std::string& name) { return hk::common::robot_name_problem(name); })
      ->capture_default_str();
  app.add_option("--out", config.out, "directory of the records")->capture_default_str();
  app.add_option("--frames", config.frames, "frames to run (0: the scenario's [experiment] frames)")
      ->capture_default_str();
  app.add_flag("--no-figures", no_figures, "write no PNG figures (CSV records only)");
  app.add_option("--stats-json", stats_json,
                 "write the run's figures (frames, simulated and wall-clock seconds) as JSON");
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;
  try {
    hk::experiment::read_scenario(scenario, config);
    const auto start = std::chrono::steady_clock::now();
    hk::experiment::LockstepExperiment run(config);
    run.run();
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double simulated_s = run.plant().time_s();
    bool figures = false;
    if (!no_figures) {
      hk::monitor::FigureRenderer renderer("hk-experiment: " + config.robot);
      hk::monitor::FigureInputs inputs = run.monitor().figure_inputs(config.robot);
      inputs.svg = true;
      figures = renderer.render(inputs) && renderer.finish();
    }
    std::printf(
        "hk-experiment: %s: %llu frames, %.1f s simulated in %.2f s (%.0fx real time); records "
        "in %s%s\n",
        config.robot.c_str(), static_cast<unsigned long long>(run.frames()), simulated_s, wall_s,
        wall_s > 0 ? simulated_s / wall_s : 0.0, run.monitor().dir().c_str(),
        no_figures ? ""
        : figures  ? ", figures there"
                   : ", figures failed");
    if (!stats_json.empty()) {
      const nlohmann::json stats = {{"robot", config.robot},
                                    {"frames", run.frames()},
                                    {"simulated_s", simulated_s},
                                    {"wall_s", wall_s},
                                    {"real_time_factor", wall_s > 0 ? simulated_s / wall_s : 0.0},
                                    {"cpu_s", hk::common::cpu_seconds()},
                                    {"figures", figures}};
      hk::common::write_file_atomically(stats_json, stats.dump(2) + "\n");
    }
    return no_figures || figures ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-experiment: %s\n", e.what());
    return 1;
  }
}
