// SPDX-License-Identifier: Apache-2.0
#include "hk/common/robot_name.hpp"

#include <cstdio>
#include <stdexcept>

namespace hk::common {
namespace {

bool identifier_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

}  // namespace

bool is_robot_name(std::string_view name) {
  if (name.empty() || name.size() > kRobotNameMax) return false;
  for (const char c : name) {
    if (!identifier_char(c)) return false;
  }
  return true;
}

std::string robot_name_problem(std::string_view name) {
  if (is_robot_name(name)) return {};
  if (name.empty()) return "empty";
  if (name.size() > kRobotNameMax) {
    return "longer than " + std::to_string(kRobotNameMax) + " characters (" +
           std::to_string(name.size()) + ")";
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    if (!identifier_char(name[i])) {
      return "character " + std::to_string(i + 1) + " is not one of A-Z a-z 0-9 _ -";
    }
  }
  return {};
}

std::string robot_directory(const std::string& root, std::string_view name) {
  const std::string problem = robot_name_problem(name);
  if (!problem.empty()) {
    throw std::invalid_argument("not a robot name ('" + log_excerpt(name) + "'): " + problem);
  }
  return root + "/" + std::string(name);
}

std::string log_excerpt(std::string_view text, std::size_t max) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (text.size() > max) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace hk::common
