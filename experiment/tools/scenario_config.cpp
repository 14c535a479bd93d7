// SPDX-License-Identifier: Apache-2.0
#include "scenario_config.hpp"

#include <stdexcept>
#include <vector>

#include <CLI/CLI.hpp>

#include "hk/common/atomic_file.hpp"
#include "hk/common/config_file.hpp"
#include "hk/node/controller_flags.hpp"
#include "hk/node/monitor_flags.hpp"
#include "hk/node/parameter_commands.hpp"
#include "hk/node/parameter_wire.hpp"
#include "hk/node/plant_flags.hpp"
#include "parameter_flags.hpp"

namespace hk::experiment {
namespace {

// The table's flags parsed by `app` as the daemon parses them (CLI11, the file's flags first).
void parse_table(CLI::App& app, const std::string& text, const std::string& path,
                 const std::string& table) {
  std::vector<std::string> args{app.get_name()};
  for (const auto& e : hk::common::parse_config_text(text, path, table)) {
    if (app.get_option_no_throw("--" + e.name) == nullptr) {
      throw std::runtime_error(path + " line " + std::to_string(e.line) + ": [" + table +
                               "] key '" + e.name + "' is not a setting hk-experiment takes");
    }
    args.push_back("--" + e.name + "=" + e.value);
  }
  std::vector<const char*> pointers;
  for (const auto& a : args) pointers.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    throw std::runtime_error(path + ": [" + table + "]: " + e.what());
  }
}

}  // namespace

void read_scenario(const std::string& path, ExperimentConfig& config) {
  const std::string text = hk::common::read_file(path, hk::common::kMaxConfigBytes);

  CLI::App plant_app{"", "[plant]"};
  hk::node::PlantFlags plant;
  hk::node::PlantNodeConfig plant_node;
  hk::node::add_plant_flags(plant_app, plant, plant_node);
  parse_table(plant_app, text, path, "plant");
  config.plant = hk::node::plant_config(plant);
  config.control_interval = plant_node.control_interval;

  CLI::App controller_app{"", "[controller]"};
  hk::node::ControllerNodeConfig controller;
  hk::node::add_controller_flags(controller_app, controller);
  const hk::controller::ParameterFlags parameters(controller_app);
  parse_table(controller_app, text, path, "controller");
  if (const std::string error = parameters.apply(controller.params); !error.empty()) {
    throw std::runtime_error(path + ": [controller]: " + error);
  }
  config.controller = controller.params;
  config.state_every = controller.state_every;

  CLI::App monitor_app{"", "[monitor]"};
  hk::node::add_analysis_flags(monitor_app, config.analysis, config.max_hz);
  parse_table(monitor_app, text, path, "monitor");
  if (const std::string problem = hk::node::analysis_problem(config.analysis); !problem.empty()) {
    throw std::runtime_error(path + ": [monitor]: " + problem);
  }

  std::vector<hk::ParameterUpdate> updates;
  if (const std::string error =
          hk::common::parse_schedule_text(text, path).empty()
              ? ""
              : hk::node::read_toml_schedule(text, path, config.robot, 1, updates);
      !error.empty()) {
    throw std::runtime_error(error);
  }
  config.schedule.clear();
  for (const auto& u : updates) config.schedule.push_back(hk::node::request_from_wire(u));

  if (config.frames == 0) {
    const std::string frames = hk::common::experiment_value(text, path, "frames");
    try {
      std::size_t used = 0;
      config.frames = std::stoull(frames, &used);
      if (used != frames.size()) throw std::invalid_argument(frames);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": [experiment] frames is not a whole number ('" + frames +
                               "'; or give --frames)");
    }
  }
}

}  // namespace hk::experiment
