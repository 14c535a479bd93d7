// SPDX-License-Identifier: Apache-2.0
// hk-param: read and change a running controller's parameters over hk/params, like `ros2 param`.
//
//   hk-param ROBOT list
//   hk-param ROBOT get NAME
//   hk-param ROBOT set NAME VALUE [--at-step K]     (C and h: VALUE is comma-separated, row-major)
//   hk-param ROBOT apply FILE                       (a schedule: one "[@STEP] NAME VALUE" a line)
//
// A schedule sends every line as its own request and waits for all the answers (a controller
// that has not started yet answers when its first sensor frame arrives); '#' starts a comment.
// Waits for the controller's answer on hk/param_status and prints it. Exit status: 0 applied,
// scheduled or answered; 1 rejected (the reason is printed); 2 bad command line; 3 no answer
// within --timeout.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bounds.h"
#include "hk/common/command_line.hpp"
#include "hk/controller/parameter_requests.hpp"

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "paramsPubSubTypes.h"

namespace {

const char* result_name(hk::ParameterResult r) {
  switch (r) {
    case hk::PARAM_APPLIED:
      return "applied";
    case hk::PARAM_SCHEDULED:
      return "scheduled";
    case hk::PARAM_REJECTED_UNKNOWN_NAME:
      return "rejected (unknown name)";
    case hk::PARAM_REJECTED_OUT_OF_RANGE:
      return "rejected (out of range)";
    case hk::PARAM_REJECTED_NOT_A_NUMBER:
      return "rejected (not a number)";
    case hk::PARAM_REJECTED_WRONG_SHAPE:
      return "rejected (wrong shape)";
    case hk::PARAM_REJECTED_NOT_AT_RUNTIME:
      return "rejected (not at runtime)";
    case hk::PARAM_REJECTED_QUEUE_FULL:
      return "rejected (queue full)";
    case hk::PARAM_REJECTED_STEP_PASSED:
      break;
  }
  return "rejected (step passed)";
}

bool accepted(hk::ParameterResult r) { return r == hk::PARAM_APPLIED || r == hk::PARAM_SCHEDULED; }

bool parse_values(const std::string& text, std::vector<double>& out) {
  std::stringstream s(text);
  std::string field;
  while (std::getline(s, field, ',')) {
    char* end = nullptr;
    const double v = std::strtod(field.c_str(), &end);
    if (field.empty() || *end != '\0') return false;
    out.push_back(v);
  }
  return !out.empty();
}

struct Request {
  hk::ParameterUpdate update;
  bool answered = false;
};

// A parameter's name on the wire: the flags spell it with dashes (--eps-c), the table with
// underscores (eps_c); both are accepted here.
std::string wire_name(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

// One update from NAME and VALUE text; an empty string on success, else the error.
std::string make_set(const std::string& robot, const std::string& name, const std::string& text,
                     long long at_step, std::uint64_t id, hk::ParameterUpdate& update) {
  update.robot(robot);
  update.request_id(id);
  update.name(name);
  update.apply_at_step(at_step);
  update.action(hk::PARAM_SET);
  std::vector<double> values;
  if (!parse_values(text, values))
    return "'" + text + "' is not a number (or a comma-separated list)";
  if (hk::controller::is_matrix_parameter(name)) {
    update.values(values);
  } else if (values.size() == 1) {
    update.value(values[0]);
  } else {
    return "'" + name + "' takes one value";
  }
  return "";
}

// The schedule file: "[@STEP] NAME VALUE" per line.
std::string read_schedule(const std::string& robot, const std::string& path, std::uint64_t first_id,
                          std::vector<Request>& out) {
  std::ifstream in(path);
  if (!in) return "cannot read " + path;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first, name, value, extra;
    if (!(fields >> first)) continue;
    long long at_step = -1;
    if (first[0] == '@') {
      char* end = nullptr;
      at_step = std::strtoll(first.c_str() + 1, &end, 10);
      if (first.size() < 2 || *end != '\0' || at_step < 0) {
        return path + ":" + std::to_string(number) + ": '" + first + "' is not @STEP";
      }
      fields >> name;
    } else {
      name = first;
    }
    name = wire_name(name);
    if (!(fields >> value) || (fields >> extra)) {
      return path + ":" + std::to_string(number) + ": expected [@STEP] NAME VALUE";
    }
    Request r;
    const std::string error =
        make_set(robot, name, value, at_step, first_id + out.size(), r.update);
    if (!error.empty()) return path + ":" + std::to_string(number) + ": " + error;
    out.push_back(r);
  }
  if (out.empty()) return path + ": no request in the file";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot, action, name, value_text, profile = "default";
  long long at_step = -1;
  int domain = 0;
  double timeout_s = 5.0;
  CLI::App app{"hk-param: list, get or set a running hk-controller's parameters.", "hk-param"};
  hk::common::add_version_flag(app, hk::WIRE_VERSION_CURRENT);
  app.add_option("robot", robot, "robot name ([A-Za-z0-9_-], 1 to 31 characters)")
      ->required()
      ->check([](const std::string& s) { return hk::common::robot_name_problem(s); });
  app.add_option("action", action, "list, get, set or apply")
      ->required()
      ->check(CLI::IsMember({"list", "get", "set", "apply"}));
  app.add_option("name", name, "parameter name (see list), or C / h; apply: the schedule file");
  app.add_option("value", value_text, "new value (C and h: comma-separated, row-major)");
  app.add_option("--at-step", at_step, "apply at this controller step instead of at once")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--domain", domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", profile, hk::common::kProfileOptionHelp)->capture_default_str();
  app.add_option("--timeout", timeout_s, "seconds to wait for the answer")->capture_default_str();
  if (const int status = hk::common::parse_flags(app, argc, argv); status >= 0) return status;
  if (action != "apply") name = wire_name(name);
  if (action != "list" && name.empty()) {
    std::fprintf(stderr, "hk-param: '%s' needs a parameter name\n", action.c_str());
    return 2;
  }
  if (action == "set" && value_text.empty()) {
    std::fprintf(stderr, "hk-param: 'set' needs a value\n");
    return 2;
  }

  const std::uint64_t first_id = (static_cast<std::uint64_t>(::getpid()) << 32) ^
                                 static_cast<std::uint64_t>(hk::common::monotonic_ns());
  std::vector<Request> requests;
  if (action == "apply") {
    if (const std::string error = read_schedule(robot, name, first_id, requests); !error.empty()) {
      std::fprintf(stderr, "hk-param: %s\n", error.c_str());
      return 2;
    }
  } else {
    Request r;
    r.update.robot(robot);
    r.update.request_id(first_id);
    r.update.name(name);
    r.update.apply_at_step(at_step);
    if (action == "set") {
      if (const std::string error = make_set(robot, name, value_text, at_step, first_id, r.update);
          !error.empty()) {
        std::fprintf(stderr, "hk-param: %s\n", error.c_str());
        return 2;
      }
    } else {
      r.update.action(action == "list" ? hk::PARAM_LIST : hk::PARAM_GET);
    }
    requests.push_back(r);
  }
  if (requests.size() > 32) {
    std::fprintf(stderr, "hk-param: %zu requests: at most 32 at a time (the topic's history)\n",
                 requests.size());
    return 2;
  }

  try {
    hk::common::DdsParticipant participant(domain, profile, "hk-param", "operator");
    hk::common::TopicWriter<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> writer(
        participant, hk::topics::kParams, robot, hk::common::params_writer_qos());
    hk::common::TopicReader<hk::ParameterStatus, hk::ParameterStatusPubSubType> reader(
        participant, hk::topics::kParamStatus, robot, hk::common::params_reader_qos());
    for (auto& r : requests) writer.write(r.update);
    const std::int64_t deadline =
        hk::common::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
    std::int64_t quiet_until = 0;
    std::size_t answered = 0;
    int answers = 0;
    bool all_accepted = true;
    const bool setting = action == "set" || action == "apply";
    hk::ParameterStatus status;
    while (hk::common::monotonic_ns() < (quiet_until > 0 ? quiet_until : deadline)) {
      reader.wait(std::chrono::milliseconds(50));
      while (reader.take(status)) {
        if (status.robot() != robot) continue;
        Request* r = nullptr;
        for (auto& candidate : requests) {
          if (candidate.update.request_id() == status.request_id()) r = &candidate;
        }
        if (r == nullptr || (setting && r->answered)) continue;
        ++answers;
        if (setting) {
          r->answered = true;
          ++answered;
          std::printf("%s %s: %s at step %llu%s%s\n", robot.c_str(), status.name().c_str(),
                      result_name(status.result()), static_cast<unsigned long long>(status.step()),
                      status.reason().size() > 0 ? ": " : "", status.reason().c_str());
          all_accepted = all_accepted && accepted(status.result());
        } else if (status.result() == hk::PARAM_APPLIED) {
          std::printf("%-18s %-12g [%g, %g]  %s\n", status.name().c_str(), status.value(),
                      status.min_value(), status.max_value(), status.reason().c_str());
        } else {
          std::printf("%s: %s\n", status.name().c_str(), status.reason().c_str());
          all_accepted = false;
        }
        // A set or get has one answer each; a list ends when the answers stop coming.
        if (action == "list") {
          quiet_until = hk::common::monotonic_ns() + 300000000LL;
        } else if (!setting || answered == requests.size()) {
          quiet_until = hk::common::monotonic_ns();
        }
      }
      std::fflush(stdout);
    }
    if (answers == 0 || (setting && answered < requests.size())) {
      std::fprintf(stderr,
                   "hk-param: %s from robot '%s' within %.1f s (is hk-controller running, "
                   "domain %d?)\n",
                   answers == 0 ? "no answer" : "not every request was answered", robot.c_str(),
                   timeout_s, domain);
      return 3;
    }
    return all_accepted ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hk-param: %s\n", e.what());
    return 1;
  }
}
