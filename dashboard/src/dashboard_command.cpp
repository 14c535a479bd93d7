// SPDX-License-Identifier: Apache-2.0
#include "hk/dashboard/dashboard_command.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "hk/common/robot_name.hpp"

namespace hk::dashboard {

std::string parse_dashboard_command(const std::string& text, DashboardCommand* out) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return "not a JSON object";
  const auto field = [&j](const char* key) -> const nlohmann::json* {
    const auto found = j.find(key);
    return found == j.end() ? nullptr : &*found;
  };
  const nlohmann::json* type = field("type");
  const nlohmann::json* robot = field("robot");
  if (type == nullptr || !type->is_string()) return "no \"type\"";
  if (robot == nullptr || !robot->is_string()) return "no \"robot\"";
  DashboardCommand c;
  c.robot = robot->get<std::string>();
  if (const std::string problem = hk::common::robot_name_problem(c.robot); !problem.empty()) {
    return "robot: " + problem;
  }
  if (*type == "list") {
    c.type = DashboardCommand::Type::kList;
    *out = c;
    return "";
  }
  if (*type != "set") return "\"type\" must be \"set\" or \"list\"";
  c.type = DashboardCommand::Type::kSet;
  const nlohmann::json* name = field("name");
  const nlohmann::json* value = field("value");
  if (name == nullptr || !name->is_string()) return "no \"name\"";
  c.name = name->get<std::string>();
  if (c.name.empty() || c.name.size() > 31) return "a name of 1 to 31 characters is expected";
  for (char ch : c.name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return "a name of a-z, 0-9, '_' and '-' is expected";
  }
  if (value == nullptr || !value->is_number()) return "no numeric \"value\"";
  c.value = value->get<double>();
  if (!std::isfinite(c.value)) return "the value must be finite";
  *out = c;
  return "";
}

}  // namespace hk::dashboard
