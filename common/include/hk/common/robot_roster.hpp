// SPDX-License-Identifier: Apache-2.0
#pragma once
// The robots one daemon serves (a fleet), parsed from --robots, in one place:
//   LIST    a,b,c       robot names (robot_name.hpp), each once
//   PREFIX:N            N robots PREFIX-0 ... PREFIX-(N-1), numbered with as many digits as
//                       N - 1 has (fleet:100 is fleet-00 ... fleet-99), so names sort as numbers
// At most kMaxFleetRobots robots, every name a robot name, none twice: anything else is refused
// with the reason, never repaired or truncated. A daemon with --name NAME is the fleet of one.
// The roster is sorted: index_of() finds a robot by binary search, without allocating (the
// fleet readers' listeners call it for every sample).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace hk::common {

inline constexpr int kMaxFleetRobots = 256;
inline constexpr std::size_t kRobotListTextMax = 16384;

class RobotRoster {
 public:
  // Empty when `text` is a robot list (above), filling `out`; else why not.
  static std::string parse(std::string_view text, RobotRoster& out);
  // The fleet of one. Throws std::invalid_argument when `name` is not a robot name.
  static RobotRoster of_one(const std::string& name);

  int size() const { return static_cast<int>(names_.size()); }
  const std::string& name(int index) const { return names_[static_cast<std::size_t>(index)]; }
  const std::vector<std::string>& names() const { return names_; }
  // The robot's index, or -1 when it is not in the roster.
  int index_of(std::string_view robot) const;
  // "a,b,c": a DDS partition list (dds_participant.hpp) naming every robot of the roster.
  std::string partitions() const;
  // What a daemon's log lines name: the robot of a fleet of one, else "fleet of N".
  std::string label() const;

 private:
  std::vector<std::string> names_;  // sorted, unique
};

}  // namespace hk::common
