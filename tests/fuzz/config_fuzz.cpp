// SPDX-License-Identifier: Apache-2.0
// libFuzzer: the daemons' --config file reader on arbitrary text, as hk-controller uses it: the
// TOML reader (hk/common/config_file.hpp, on toml++) turns the file into flags, CLI11 parses them
// with every parameter of the table, and the table validates them. Nothing may crash. (CLI11 2.1's
// own config parser crashed here: corpus/config/crash-cli11-array-*.)
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hk/common/config_file.hpp"
#include "parameter_flags.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CLI::App app{"config fuzz", "hk-fuzz"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  hk::controller::ParameterFlags flags(app);
  std::string name = "robot";
  double rate = 50;
  bool fresh = false;
  app.add_option("--name", name);
  app.add_option("--rate", rate)->check(CLI::Range(1.0, 1000.0));
  app.add_flag("--fresh", fresh);
  try {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    // The scenario parts of the file too: hk-param's schedule, experiment.sh's table.
    try {
      (void)hk::common::parse_schedule_text(text, "fuzz.toml");
    } catch (const std::runtime_error&) {
    }
    try {
      (void)hk::common::experiment_value(text, "fuzz.toml", "frames");
    } catch (const std::runtime_error&) {
    }
    const auto entries = hk::common::parse_config_text(text, "fuzz.toml", "controller");
    std::vector<std::string> args = {"hk-fuzz"};
    for (const auto& e : entries) args.push_back("--" + e.name + "=" + e.value);
    std::vector<const char*> pointers;
    for (const auto& a : args) pointers.push_back(a.c_str());
    app.parse(static_cast<int>(pointers.size()), pointers.data());
    hk::controller::ControllerParams params;
    (void)flags.apply(params);
  } catch (const CLI::Error&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
