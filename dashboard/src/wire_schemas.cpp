// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/wire_schemas.hpp"

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "hk/common/topic_names.hpp"

namespace hk::dashboard {

// wire_idl_texts.cpp (generated): the idl/ files by name.
const std::map<std::string, std::string>& wire_idl_files();

namespace {

void inline_file(const std::string& file,
                 const std::function<std::string(const std::string&)>& lookup, int depth,
                 std::set<std::string>* done, std::string* out) {
  if (depth > 8) throw std::invalid_argument("IDL includes nested deeper than 8 at " + file);
  if (!done->insert(file).second) return;
  const std::string text = lookup(file);
  if (text.empty()) throw std::invalid_argument("IDL file " + file + " not found");
  std::istringstream lines(text);
  const std::string directive = "#include \"";
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line.compare(first, directive.size(), directive) == 0) {
      const auto start = first + directive.size();
      const auto end = line.find('"', start);
      if (end == std::string::npos) throw std::invalid_argument("a bad #include in " + file);
      inline_file(line.substr(start, end - start), lookup, depth + 1, done, out);
      continue;
    }
    *out += line;
    *out += '\n';
  }
}

}  // namespace

const std::vector<WireTopic>& wire_topics() {
  static const std::vector<WireTopic> topics = {
      {hk::topics::kSensors, "hk::SensorFrame", "loop.idl"},
      {hk::topics::kMotors, "hk::MotorFrame", "loop.idl"},
      {hk::topics::kState, "hk::ControllerState", "state.idl"},
      {hk::topics::kParams, "hk::ParameterUpdate", "params.idl"},
      {hk::topics::kParamStatus, "hk::ParameterStatus", "params.idl"},
      {hk::topics::kPose, "hk::PlantPose", "observation.idl"},
      {hk::topics::kHealth, "hk::DaemonHealth", "observation.idl"},
      {hk::topics::kMonitorReport, "hk::MonitorReport", "observation.idl"}};
  return topics;
}

std::string wire_idl_text(const std::string& file) {
  const auto& files = wire_idl_files();
  const auto found = files.find(file);
  return found == files.end() ? std::string() : found->second;
}

std::string resolve_idl_includes(const std::string& file,
                                 const std::function<std::string(const std::string&)>& lookup) {
  std::set<std::string> done;
  std::string out;
  inline_file(file, lookup, 0, &done, &out);
  return out;
}

std::string wire_schema(const WireTopic& topic) {
  return resolve_idl_includes(topic.idl_file, wire_idl_text);
}

}  // namespace hk::dashboard
