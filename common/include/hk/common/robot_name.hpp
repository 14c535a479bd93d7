// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a robot name is, in one place. Every entry that takes a robot name (a DDS sample, a flag, a
// config key) checks it here; a name that fails is rejected, never truncated or repaired.
//   robot name: [A-Za-z0-9_-]{1,31}
// Such a name is safe as a path component (no '/', no '.', not empty) and in any script or log
// text. Files of a robot live in robot_directory(root, name), which refuses anything else.

#include <cstddef>
#include <string>
#include <string_view>

namespace hk::common {

inline constexpr std::size_t kRobotNameMax = 31;

// Empty when `name` is a robot name, else why not ("longer than 31 characters", ...).
std::string robot_name_problem(std::string_view name);
// The same test without a reason: allocates nothing (for the receive paths).
bool is_robot_name(std::string_view name);

// root + "/" + name. Throws std::invalid_argument when `name` is not a robot name, so the result
// always stays directly under `root`.
std::string robot_directory(const std::string& root, std::string_view name);

// At most `max` characters of untrusted text for a log line: printable ASCII as it is, every other
// byte as \xNN, and "..." with the full length when it was cut.
std::string log_excerpt(std::string_view text, std::size_t max = 40);

}  // namespace hk::common
