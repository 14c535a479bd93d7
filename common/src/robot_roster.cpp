// SPDX-License-Identifier: Apache-2.0
#include "hk/common/robot_roster.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

// PREFIX:N into `names`; empty or the reason.
std::string numbered(std::string_view prefix, std::string_view count,
                     std::vector<std::string>& names) {
  if (const std::string p = robot_name_problem(prefix); !p.empty()) {
    return "fleet prefix '" + log_excerpt(prefix) + "': " + p;
  }
  int n = 0;
  const char* end = count.data() + count.size();
  const auto parsed = std::from_chars(count.data(), end, n);
  if (count.empty() || parsed.ec != std::errc() || parsed.ptr != end || n < 1 ||
      n > kMaxFleetRobots) {
    return "fleet size '" + log_excerpt(count) + "': not a number from 1 to " +
           std::to_string(kMaxFleetRobots);
  }
  const std::size_t digits = std::to_string(n - 1).size();
  if (prefix.size() + 1 + digits > kRobotNameMax) {
    return "fleet prefix '" + std::string(prefix) + "': with '-" + std::string(digits, '9') +
           "' longer than " + std::to_string(kRobotNameMax) + " characters";
  }
  for (int i = 0; i < n; ++i) {
    std::string number = std::to_string(i);
    number.insert(0, digits - number.size(), '0');
    names.push_back(std::string(prefix) + "-" + number);
  }
  return {};
}

}  // namespace

std::string RobotRoster::parse(std::string_view text, RobotRoster& out) {
  if (text.empty()) return "no robots given";
  if (text.size() > kRobotListTextMax) {
    return "robot list longer than " + std::to_string(kRobotListTextMax) + " characters";
  }
  std::vector<std::string> names;
  if (const auto colon = text.find(':'); colon != std::string_view::npos) {
    if (std::string p = numbered(text.substr(0, colon), text.substr(colon + 1), names); !p.empty())
      return p;
  } else {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string_view name = text.substr(start, comma - start);
      if (const std::string p = robot_name_problem(name); !p.empty()) {
        return "robot " + std::to_string(names.size() + 1) + " '" + log_excerpt(name) + "': " + p;
      }
      if (names.size() == static_cast<std::size_t>(kMaxFleetRobots)) {
        return "more than " + std::to_string(kMaxFleetRobots) + " robots";
      }
      names.emplace_back(name);
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
  }
  std::sort(names.begin(), names.end());
  if (const auto twice = std::adjacent_find(names.begin(), names.end()); twice != names.end()) {
    return "robot '" + *twice + "' given twice";
  }
  out.names_ = std::move(names);
  return {};
}

RobotRoster RobotRoster::of_one(const std::string& name) {
  if (const std::string p = robot_name_problem(name); !p.empty()) {
    throw std::invalid_argument("robot name '" + log_excerpt(name) + "': " + p);
  }
  RobotRoster roster;
  roster.names_.push_back(name);
  return roster;
}

int RobotRoster::index_of(std::string_view robot) const {
  const auto found =
      std::lower_bound(names_.begin(), names_.end(), robot,
                       [](const std::string& a, std::string_view b) { return a < b; });
  if (found == names_.end() || *found != robot) return -1;
  return static_cast<int>(found - names_.begin());
}

std::string RobotRoster::partitions() const {
  std::string list;
  for (const auto& n : names_) {
    if (!list.empty()) list += ',';
    list += n;
  }
  return list;
}

std::string RobotRoster::label() const {
  return size() == 1 ? names_.front() : "fleet of " + std::to_string(size());
}

}  // namespace hk::common
