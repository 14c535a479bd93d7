// SPDX-License-Identifier: Apache-2.0
#pragma once
// A daemon's command line: --config FILE read strictly first (config_file.hpp), then CLI11.
// Header-only, for the daemons (which link CLI11); hk_common itself does not.

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hk/common/config_file.hpp"

namespace hk::common {

// --version, the same in every binary: "hk-plant 0.6.0 (wire contract 2)". HK_VERSION is the
// project's version (CMakeLists.txt).
inline void add_version_flag(CLI::App& app, unsigned wire_version) {
  app.set_version_flag("--version", app.get_name() + " " + HK_VERSION + " (wire contract " +
                                        std::to_string(wire_version) + ")");
}

// The --config option, documented the same way in every daemon.
inline CLI::Option* add_config_option(CLI::App& app, std::string& path) {
  return app.add_option("--config", path,
                        "read flags from FILE first: one 'name = value' a line (the flag's name "
                        "without --, '#' comments); flags given here override it");
}

// Parses argv with the --config file's flags first. Returns -1 when the program goes on, else
// its exit status (--help, --version, a bad flag or config file).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> args;
  try {
    args = with_config_file(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  std::vector<const char*> pointers;
  for (const auto& a : args) pointers.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return -1;
}

}  // namespace hk::common
