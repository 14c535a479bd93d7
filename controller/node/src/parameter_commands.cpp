// SPDX-License-Identifier: Apache-2.0
#include "hk/node/parameter_commands.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "hk/common/atomic_file.hpp"
#include "hk/common/config_file.hpp"
#include "hk/controller/parameter_requests.hpp"

namespace hk::node {

std::string wire_name(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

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

namespace {

// A set request of NAME (on-wire spelling) to `values`. Returns "" or the error.
std::string fill_set(const std::string& robot, const std::string& name,
                     const std::vector<double>& values, long long at_step, std::uint64_t id,
                     hk::ParameterUpdate& update) {
  update.robot(robot);
  update.request_id(id);
  update.name(name);
  update.apply_at_step(at_step);
  update.action(hk::PARAM_SET);
  if (hk::controller::is_matrix_parameter(name)) {
    update.values(values);
  } else if (values.size() == 1) {
    update.value(values[0]);
  } else {
    return "'" + name + "' takes one value";
  }
  return "";
}

}  // namespace

std::string make_set(const std::string& robot, const std::string& name, const std::string& text,
                     long long at_step, std::uint64_t id, hk::ParameterUpdate& update) {
  std::vector<double> values;
  if (!parse_values(text, values)) {
    return "'" + text + "' is not a number (or a comma-separated list)";
  }
  return fill_set(robot, name, values, at_step, id, update);
}

std::string read_schedule(std::istream& in, const std::string& source, const std::string& robot,
                          std::uint64_t first_id, std::vector<hk::ParameterUpdate>& out) {
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = source + ":" + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first, name, value, extra;
    if (!(fields >> first)) continue;
    long long at_step = -1;
    if (first[0] == '@') {
      char* end = nullptr;
      at_step = std::strtoll(first.c_str() + 1, &end, 10);
      if (first.size() < 2 || *end != '\0' || at_step < 0) {
        return where + "'" + first + "' is not @STEP";
      }
      fields >> name;
    } else {
      name = first;
    }
    if (!(fields >> value) || (fields >> extra)) return where + "expected [@STEP] NAME VALUE";
    hk::ParameterUpdate u;
    const std::string error =
        make_set(robot, wire_name(name), value, at_step, first_id + out.size(), u);
    if (!error.empty()) return where + error;
    out.push_back(u);
  }
  if (out.empty()) return source + ": no request in the file";
  return "";
}

std::string read_toml_schedule(const std::string& text, const std::string& source,
                               const std::string& robot, std::uint64_t first_id,
                               std::vector<hk::ParameterUpdate>& out) {
  std::vector<hk::common::ScheduleEntry> entries;
  try {
    entries = hk::common::parse_schedule_text(text, source);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  for (const auto& e : entries) {
    const std::string where = source + " line " + std::to_string(e.line) + ": ";
    hk::ParameterUpdate u;
    const std::string error =
        fill_set(robot, wire_name(e.name), e.values, e.step, first_id + out.size(), u);
    if (!error.empty()) return where + error;
    out.push_back(u);
  }
  if (out.empty()) return source + ": no [[schedule]] request in the file";
  return "";
}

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

std::string read_schedule_file(const std::string& path, const std::string& robot,
                               std::uint64_t first_id, std::vector<hk::ParameterUpdate>& out) {
  try {
    const std::string text = hk::common::read_file(path, hk::common::kMaxConfigBytes);
    if (std::filesystem::path(path).extension() == ".toml") {
      return read_toml_schedule(text, path, robot, first_id, out);
    }
    std::istringstream in(text);
    return read_schedule(in, path, robot, first_id, out);
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace hk::node
