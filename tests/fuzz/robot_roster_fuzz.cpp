// SPDX-License-Identifier: Apache-2.0
// libFuzzer: --robots on arbitrary text. Nothing may crash; whatever is accepted is a sorted
// roster of at most kMaxFleetRobots distinct robot names, each found again by index_of().
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hk/common/robot_name.hpp"
#include "hk/common/robot_roster.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hk::common::RobotRoster roster;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!hk::common::RobotRoster::parse(text, roster).empty()) return 0;
  if (roster.size() < 1 || roster.size() > hk::common::kMaxFleetRobots) std::abort();
  for (int i = 0; i < roster.size(); ++i) {
    if (!hk::common::is_robot_name(roster.name(i))) std::abort();
    if (i > 0 && !(roster.name(i - 1) < roster.name(i))) std::abort();
    if (roster.index_of(roster.name(i)) != i) std::abort();
  }
  return 0;
}
