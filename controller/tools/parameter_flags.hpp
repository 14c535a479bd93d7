// SPDX-License-Identifier: Apache-2.0
#pragma once
// The parameter table as command-line flags (CLI11), shared by hk-replay and hk-controller:
// every table entry becomes --name-with-dashes with its description, default and range in --help.

#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "hk/controller/parameter_table.hpp"

namespace hk::controller {

class ParameterFlags {
 public:
  // Adds one flag per table entry to `app`.
  explicit ParameterFlags(CLI::App& app) {
    for (const auto& spec : parameter_table()) {
      const std::string name(spec.name);
      values_[name] = spec.default_value;
      app.add_option(flag_name(spec), values_[name], help_text(spec))
          ->type_name(type_name(spec.kind));
    }
  }

  // The parameters given on the command line (defaults elsewhere). Returns "" or the reason the
  // first invalid value was refused.
  std::string apply(ControllerParams& params) const {
    for (const auto& [name, value] : values_) {
      const SetResult result = set_parameter(params, name, value, ParameterPhase::kStartUp);
      if (!result.applied()) return result.reason.str();
    }
    return "";
  }

 private:
  static std::string help_text(const ParameterSpec& spec) {
    char range[160];
    std::snprintf(range, sizeof range, " (default %g, range [%g, %g]%s)", spec.default_value,
                  spec.min_value, spec.max_value,
                  spec.phase == ParameterPhase::kStartUp ? ", start-up only" : "");
    return std::string(spec.description) + range;
  }

  static const char* type_name(ParameterKind kind) {
    switch (kind) {
      case ParameterKind::kFlag:
        return "0|1";
      case ParameterKind::kInteger:
        return "INT";
      case ParameterKind::kReal:
        break;
    }
    return "FLOAT";
  }

  std::map<std::string, double> values_;
};

}  // namespace hk::controller
