// SPDX-License-Identifier: Apache-2.0
#pragma once
// A program's command line: --config FILE read strictly first (config_file.hpp), then CLI11.
// Header-only, for the programs (which link CLI11); hk_common itself does not. The flags the
// daemons share are in daemon_options.hpp.

#include <cstdio>
#include <map>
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
                        "read flags from a TOML FILE first: 'name = value' (the flag's name "
                        "without --) at the top level or in this daemon's table ([plant], "
                        "[controller], [monitor]); flags given here override it");
}

// A flag that takes one of `words` (each choice's one word) into an enum `target`; the help shows
// the words and the default ("--mode realtime|lockstep (realtime)"), and any other word is refused
// with the words listed. Matching ignores case.
template <typename Choice>
CLI::Option* add_word_option(CLI::App& app, const std::string& flag, Choice& target,
                             const std::map<std::string, Choice>& words, const std::string& help) {
  std::vector<std::string> names;
  std::string default_word;
  for (const auto& [word, choice] : words) {
    names.push_back(word);
    if (choice == target) default_word = word;
  }
  std::string type;
  for (const auto& n : names) type += (type.empty() ? "" : "|") + n;
  return app
      .add_option_function<std::string>(
          flag,
          [&target, words](const std::string& word) {
            target = words.at(CLI::detail::to_lower(word));
          },
          help)
      ->transform(CLI::IsMember(names, CLI::ignore_case).description(""))
      ->type_name(type)
      ->default_str(default_word);
}

// The exit status of a command line CLI11 did not take: 0 for --help and --version, else 2, the
// one usage status of every binary (CLI11's own codes, 105 to 114, differ by error).
inline int usage_status(CLI::App& app, const CLI::ParseError& e) {
  return app.exit(e) == 0 ? 0 : 2;
}

// Parses argv (no --config file). Returns -1 when the program goes on, else its exit status.
inline int parse_flags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return usage_status(app, e);
  }
  return -1;
}

// Parses argv with the --config file's flags first. Returns -1 when the program goes on, else
// its exit status (--help, --version, a bad flag or config file).
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> args;
  try {
    // The daemon's own table of a scenario file: "hk-plant" reads [plant].
    std::string section = app.get_name();
    if (section.rfind("hk-", 0) == 0) section.erase(0, 3);
    args = with_config_file(
        argc, argv,
        [&app](const std::string& name) { return app.get_option_no_throw("--" + name) != nullptr; },
        section);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  std::vector<const char*> pointers;
  for (const auto& a : args) pointers.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    return usage_status(app, e);
  }
  return -1;
}

}  // namespace hk::common
