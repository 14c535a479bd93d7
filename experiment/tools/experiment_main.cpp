// SPDX-License-Identifier: Apache-2.0
// hk-experiment: one of the paper's experiments in one process, with no DDS: a scenario file ->
// ExperimentConfig (scenario_config.hpp, through the daemons' own flags) -> LockstepExperiment
// (experiment/include/hk/experiment/lockstep_experiment.hpp). It writes the records the
// distributed lockstep run writes (hk-monitor's OUT/ROBOT/*.csv), and the figures; the signatures
// are hk-signatures' (deploy/experiment.sh --offline runs both).

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/command_line.hpp"
#include "hk/common/process_stats.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/monitor/figure_renderer.hpp"
#include "hk/monitor/record_table.hpp"
#include "scenario_config.hpp"

namespace {

// A motors.csv as hk-monitor writes it (seq, t, y0 .. y{m-1}; one row a frame, seq counting up by
// one) as the rows of a replay, each motor shifted by spread_offsets(). Throws std::runtime_error
// naming the file; the values' range and the plant's motor count are checked by
// LockstepExperiment. Memory: the file is at most 64 MiB (a 20-motor run of 10 minutes is about
// 8 MiB), so its numbers take at most about 0.5 GiB while it is read, and the replay half that.
void load_replay(const std::string& path, hk::experiment::ExperimentConfig& config) {
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  constexpr int kMaxMotors = 64;
  if (std::filesystem::file_size(path) > kMaxBytes) {
    throw std::runtime_error(path + ": larger than 64 MiB");
  }
  const hk::monitor::RecordTable table = hk::monitor::RecordTable::load(path);
  int motors = 0;
  while (motors < kMaxMotors && table.has("y" + std::to_string(motors))) ++motors;
  if (motors == 0 || table.rows() == 0 || !table.has("seq")) {
    throw std::runtime_error(path + ": no seq or motor columns y0 .., or no rows");
  }
  const auto& seq = table.column("seq");
  for (std::size_t r = 0; r < seq.size(); ++r) {
    if (seq[r] != seq[0] + static_cast<double>(r)) {
      throw std::runtime_error(path + ": row " + std::to_string(r + 2) +
                               " is not the next frame (a gap in seq): not a lockstep recording");
    }
  }
  config.replay.resize(static_cast<Eigen::Index>(table.rows()), motors);
  for (int j = 0; j < motors; ++j) {
    const auto& column = table.column("y" + std::to_string(j));
    for (std::size_t r = 0; r < column.size(); ++r) {
      config.replay(static_cast<Eigen::Index>(r), j) = column[r];
    }
  }
  config.replay_offset = hk::experiment::spread_offsets(table.rows(), motors);
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario, stats_json, replay;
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
  app.add_option("--replay-motors", replay,
                 "a motors.csv of an earlier run (hk-monitor's records): the plant is sent its "
                 "motor values instead of the controller's, motor j shifted by j/m of the "
                 "recording (circularly), and the model learns from them (the babbling control; "
                 "with controller learning off)")
      ->check(CLI::ExistingFile);
  app.add_option("--stats-json", stats_json,
                 "write the run's figures (frames, simulated and wall-clock seconds) as JSON");
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;
  try {
    hk::experiment::read_scenario(scenario, config);
    if (!replay.empty()) load_replay(replay, config);
    const auto start = std::chrono::steady_clock::now();
    hk::experiment::LockstepExperiment run(config);
    config.replay.resize(0, 0);  // the run keeps its own copy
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
