// SPDX-License-Identifier: Apache-2.0
#pragma once
// A command from the dashboard's page (only read with hk-monitor --http-control), one JSON text:
//   {"type": "set", "robot": "S", "name": "eps_c", "value": 0.05}   a parameter, as hk-param sets
//   {"type": "list", "robot": "S"}                                  every parameter's value
// The robot is a valid robot name (hk/common/robot_name.hpp), the name 1 to 31 characters of
// a-z, 0-9 and '_' or '-', the value a finite number. Anything else is refused with the reason;
// whether the robot is one the monitor tracks, and whether the controller takes the value, is
// checked after this.

#include <string>

namespace hk::dashboard {

struct DashboardCommand {
  enum class Type { kSet, kList } type = Type::kList;
  std::string robot, name;
  double value = 0;
};

// Empty when `text` is a command (then *out holds it), else why it is not.
std::string parse_dashboard_command(const std::string& text, DashboardCommand* out);

}  // namespace hk::dashboard
