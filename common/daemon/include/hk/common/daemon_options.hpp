// SPDX-License-Identifier: Apache-2.0
#pragma once
// The flags every daemon shares (DaemonOptions), added and documented in one place, and the
// daemon's parse: --config first, then the command line, then the log set up from --log-level and
// --log-format.

#include <map>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bounds.h"
#include "hk/common/atomic_file.hpp"
#include "hk/common/command_line.hpp"
#include "hk/common/daemon_log.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/finite_validators.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/robot_roster.hpp"

namespace hk::common {

enum class LoopMode { kRealtime, kLockstep };

inline const char* mode_name(LoopMode mode) {
  return mode == LoopMode::kRealtime ? "realtime" : "lockstep";
}

// What every node takes from the shared flags (the base of its config struct).
struct NodeBasics {
  std::string name = "robot";
  LoopMode mode = LoopMode::kRealtime;
  int domain = 0;        // for the messages
  int wait_readers = 0;  // readers of the loop topic before the first frame or answer
};

// What every daemon's command line shares. Which of them a daemon has: DaemonFlags.
struct DaemonOptions {
  std::string name = "robot";  // the robot (kRobotName)
  std::string robots;          // a fleet instead (kFleet): robot_roster.hpp
  LoopMode mode = LoopMode::kRealtime;
  bool realtime_priority = false;  // with kMode
  int wait_readers = 0;            // kWaitReaders
  int domain = 0;
  std::string profile = "default";
  std::string stats_json;
  std::string config;
  LogLevel log_level = LogLevel::kInfo;
  LogFormat log_format = default_log_format();

  NodeBasics basics() const { return NodeBasics{name, mode, domain, wait_readers}; }
  // The robots served: --robots, else the fleet of one named by --name (both checked at parse).
  RobotRoster roster() const {
    if (robots.empty()) return RobotRoster::of_one(name);
    RobotRoster r;
    if (const std::string p = RobotRoster::parse(robots, r); !p.empty()) {
      throw std::invalid_argument("--robots: " + p);
    }
    return r;
  }
};

enum DaemonFlags : unsigned { kRobotName = 1, kMode = 2, kWaitReaders = 4, kFleet = 8 };

// The texts that differ between daemons.
struct DaemonFlagHelp {
  const char* mode = "realtime (fixed-rate loop) or lockstep";
  const char* wait_readers = "wait until this many readers are matched";
  const char* stats_json = "write the run's figures as JSON at exit";
};

// Adds --domain, --profile, --stats-json, --config, --log-level and --log-format, and those of
// `flags`: --name, --mode with --realtime-priority, --wait-readers. A flag given twice: the last
// one counts (an environment file can override a unit's default).
inline void add_daemon_flags(CLI::App& app, DaemonOptions& o, unsigned flags,
                             const DaemonFlagHelp& help = {}) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  if ((flags & kRobotName) != 0) {
    app.add_option("--name", o.name,
                   "robot name: the key of every sample ([A-Za-z0-9_-], 1 to 31 characters)")
        ->check([](const std::string& s) { return robot_name_problem(s); })
        ->capture_default_str();
  }
  if ((flags & kFleet) != 0) {
    CLI::Option* robots =
        app.add_option("--robots", o.robots,
                       "serve a fleet instead of one robot: NAME,NAME,... or PREFIX:N (N robots "
                       "PREFIX-0 ... PREFIX-(N-1), zero-padded); at most 256, each its own "
                       "instance of every topic and its own DDS partition")
            ->check([](const std::string& s) {
              RobotRoster r;
              return RobotRoster::parse(s, r);
            });
    if (CLI::Option* name = app.get_option_no_throw("--name"); name != nullptr) {
      robots->excludes(name);
    }
  }
  if ((flags & kMode) != 0) {
    const std::map<std::string, LoopMode> modes{{"realtime", LoopMode::kRealtime},
                                                {"lockstep", LoopMode::kLockstep}};
    add_word_option(app, "--mode", o.mode, modes, help.mode);
    app.add_flag("--realtime-priority", o.realtime_priority,
                 "realtime: ask for SCHED_FIFO and locked memory (says whether it got them)");
  }
  if ((flags & kWaitReaders) != 0) {
    app.add_option("--wait-readers", o.wait_readers, help.wait_readers)
        ->check(hk::common::FiniteRange(0, 64));
  }
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(hk::common::FiniteRange(0, 232))
      ->capture_default_str();
  app.add_option("--profile", o.profile, kProfileOptionHelp)->capture_default_str();
  app.add_option("--stats-json", o.stats_json, help.stats_json);
  add_config_option(app, o.config);
  const std::map<std::string, LogLevel> levels{{"debug", LogLevel::kDebug},
                                               {"info", LogLevel::kInfo},
                                               {"warning", LogLevel::kWarning},
                                               {"error", LogLevel::kError}};
  add_word_option(app, "--log-level", o.log_level, levels, "the least logged");
  const std::map<std::string, LogFormat> formats{
      {"text", LogFormat::kText}, {"journal", LogFormat::kJournal}, {"json", LogFormat::kJson}};
  add_word_option(app, "--log-format", o.log_format, formats,
                  "text, journal (syslog priorities for journald; the default under systemd) or "
                  "json (one object a line)");
}

// parse_command_line() for a daemon built with add_daemon_flags(): on success the log is set up
// from --log-level and --log-format.
inline int parse_daemon_command_line(CLI::App& app, const DaemonOptions& o, int argc, char** argv) {
  const int status = parse_command_line(app, argc, argv);
  if (status < 0) configure_log(o.log_level, o.log_format);
  return status;
}

// A daemon's command line in one object: the CLI11 app with --version and the shared flags, the
// options they fill, and what every main does with them around its node.
class DaemonCommandLine {
 public:
  DaemonCommandLine(const std::string& program, const std::string& description, unsigned flags,
                    const DaemonFlagHelp& help = {})
      : app_(description, program) {
    add_version_flag(app_, hk::WIRE_VERSION_CURRENT);
    add_daemon_flags(app_, options_, flags, help);
  }
  CLI::App& app() { return app_; }
  const DaemonOptions& options() const { return options_; }
  // -1 when the daemon goes on, else its exit status (--help, --version, a usage error).
  int parse(int argc, char** argv) { return parse_daemon_command_line(app_, options_, argc, argv); }
  // --realtime-priority in realtime mode: SCHED_FIFO and locked memory, and what it got.
  void request_realtime_if_asked() const {
    if (options_.mode != LoopMode::kRealtime || !options_.realtime_priority) return;
    log_printf(LogLevel::kInfo, "%s: %s: %s", app_.get_name().c_str(), options_.name.c_str(),
               request_realtime(80, true).message.c_str());
  }
  // --stats-json: the run's figures, written atomically.
  void write_stats(const nlohmann::json& stats) const {
    if (!options_.stats_json.empty()) {
      write_file_atomically(options_.stats_json, stats.dump(2) + "\n");
    }
  }

 private:
  CLI::App app_;
  DaemonOptions options_;
};

}  // namespace hk::common
