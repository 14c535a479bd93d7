// SPDX-License-Identifier: Apache-2.0
// hk-param: read and change a running controller's parameters over hk/params, like `ros2 param`.
//
//   hk-param ROBOT list
//   hk-param ROBOT get NAME
//   hk-param ROBOT set NAME VALUE [--at-step K]     (C and h: VALUE is comma-separated, row-major)
//   hk-param ROBOT apply FILE                       (a schedule: one "[@STEP] NAME VALUE" a line,
//                                                    or a scenario's [[schedule]] in FILE.toml)
//
// A schedule sends every line as its own request and waits for all the answers (a controller
// that has not started yet answers when its first sensor frame arrives); '#' starts a comment.
// Waits for the controller's answer on hk/param_status and prints it. Exit status: 0 applied,
// scheduled or answered; 1 rejected (the reason is printed); 2 bad command line; 3 no answer
// within --timeout. The requests are built by hk/node/parameter_commands.hpp.

#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bounds.h"
#include "hk/common/command_line.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/finite_validators.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "hk/node/parameter_commands.hpp"
#include "paramsPubSubTypes.h"

namespace {

enum class Action { kList, kGet, kSet, kApply };  // the subcommand

bool is_setting(Action action) { return action == Action::kSet || action == Action::kApply; }

// Text from the wire, as the terminal may show it: control characters escaped (a peer that writes
// hk/param_status could otherwise send terminal escape sequences).
template <typename Text>
std::string printable(const Text& text) {
  return hk::common::log_excerpt(std::string_view(text.c_str()), 1024);
}

struct Answers {
  int answers = 0;
  std::size_t answered = 0;
  bool all_accepted = true;
};

// Prints the answers to `requests` until each set has one (a list: until they stop coming).
Answers collect(hk::common::TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType>& reader,
                const std::string& robot, const std::vector<hk::ParameterUpdate>& requests,
                Action action, double timeout_s) {
  const bool setting = is_setting(action);
  std::vector<bool> answered(requests.size(), false);
  const std::int64_t deadline =
      hk::common::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  std::int64_t quiet_until = 0;
  Answers a;
  hk::ParameterStatus status;
  while (hk::common::monotonic_ns() < (quiet_until > 0 ? quiet_until : deadline)) {
    reader.wait(std::chrono::milliseconds(50));
    while (reader.take(status)) {
      if (status.robot() != robot) continue;
      std::size_t k = 0;
      while (k < requests.size() && requests[k].request_id() != status.request_id()) ++k;
      if (k == requests.size() || (setting && answered[k])) continue;
      ++a.answers;
      if (setting) {
        answered[k] = true;
        ++a.answered;
        std::printf("%s %s: %s at step %llu%s%s\n", robot.c_str(), printable(status.name()).c_str(),
                    hk::node::result_name(status.result()),
                    static_cast<unsigned long long>(status.step()),
                    status.reason().size() > 0 ? ": " : "", printable(status.reason()).c_str());
        a.all_accepted = a.all_accepted && hk::node::accepted(status.result());
      } else if (status.result() == hk::PARAM_APPLIED) {
        std::printf("%-18s %-12g [%g, %g]  %s\n", printable(status.name()).c_str(), status.value(),
                    status.min_value(), status.max_value(), printable(status.reason()).c_str());
      } else {
        std::printf("%s: %s\n", printable(status.name()).c_str(),
                    printable(status.reason()).c_str());
        a.all_accepted = false;
      }
      // A set or get has one answer each; a list ends when the answers stop coming.
      if (action == Action::kList) {
        quiet_until = hk::common::monotonic_ns() + 300000000LL;
      } else if (!setting || a.answered == requests.size()) {
        quiet_until = hk::common::monotonic_ns();
      }
    }
    std::fflush(stdout);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot, name, value_text, schedule, profile = "default";
  long long at_step = -1;
  int domain = 0;
  double timeout_s = 5.0;
  CLI::App app{"hk-param: list, get or set a running hk-controller's parameters.", "hk-param"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  app.add_option("robot", robot, "robot name ([A-Za-z0-9_-], 1 to 31 characters)")
      ->required()
      ->check([](const std::string& s) { return hk::common::robot_name_problem(s); });
  app.add_option("--domain", domain, "DDS domain id")
      ->check(hk::common::FiniteRange(0, 232))
      ->capture_default_str();
  app.add_option("--profile", profile, hk::common::kProfileOptionHelp)->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the answer")
      ->check(hk::common::FiniteRange(0.0, 3600.0))
      ->capture_default_str();
  app.require_subcommand(1);
  app.fallthrough();  // --domain and the others also after the subcommand
  Action action = Action::kList;
  const auto chosen = [&action](Action a) { return [&action, a]() { action = a; }; };
  app.add_subcommand("list", "every parameter with its value, range and meaning")
      ->callback(chosen(Action::kList));
  auto* get = app.add_subcommand("get", "one parameter")->callback(chosen(Action::kGet));
  get->add_option("name", name, "parameter name (see list)")->required();
  auto* set = app.add_subcommand("set", "change one parameter, at once or at a step")
                  ->callback(chosen(Action::kSet));
  set->add_option("name", name, "parameter name (see list), or C / h")->required();
  set->add_option("value", value_text, "new value (C and h: comma-separated, row-major)")
      ->required();
  set->add_option("--at-step", at_step, "apply at this controller step instead of at once")
      ->check(hk::common::FiniteNonNegative());
  app.add_subcommand("apply", "send a schedule file: one \"[@STEP] NAME VALUE\" a line")
      ->callback(chosen(Action::kApply))
      ->add_option("file", schedule, "the schedule")
      ->required();
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;
  name = hk::node::wire_name(name);

  const std::uint64_t first_id = (static_cast<std::uint64_t>(::getpid()) << 32) ^
                                 static_cast<std::uint64_t>(hk::common::monotonic_ns());
  std::vector<hk::ParameterUpdate> requests;
  std::string error;
  if (action == Action::kApply) {
    error = hk::node::read_schedule_file(schedule, robot, first_id, requests);
  } else {
    hk::ParameterUpdate u;
    if (action == Action::kSet) {
      error = hk::node::make_set(robot, name, value_text, at_step, first_id, u);
    } else {
      u.robot(robot);
      u.request_id(first_id);
      u.name(name);
      u.action(action == Action::kList ? hk::PARAM_LIST : hk::PARAM_GET);
    }
    requests.push_back(u);
  }
  if (error.empty() && requests.size() > 32) {
    error =
        std::to_string(requests.size()) + " requests: at most 32 at a time (the topic's history)";
  }
  if (!error.empty()) {
    std::fprintf(stderr, "hk-param: %s\n", error.c_str());
    return 2;
  }

  try {
    hk::common::DdsParticipant participant(domain, profile, "hk-param", "operator");
    hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> writer(
        participant, hk::topics::kParams, robot, hk::common::params_writer_qos());
    hk::common::TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType> reader(
        participant, hk::topics::kParamStatus, robot, hk::common::params_reader_qos());
    for (auto& r : requests) writer.write(r);
    const Answers a = collect(reader, robot, requests, action, timeout_s);
    if (a.answers == 0 || (is_setting(action) && a.answered < requests.size())) {
      std::fprintf(stderr,
                   "hk-param: %s from robot '%s' within %.1f s (is hk-controller running, "
                   "domain %d?)\n",
                   a.answers == 0 ? "no answer" : "not every request was answered", robot.c_str(),
                   timeout_s, domain);
      return 3;
    }
    return a.all_accepted ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-param: %s\n", e.what());
    return 1;
  }
}
