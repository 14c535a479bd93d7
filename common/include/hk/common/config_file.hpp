// SPDX-License-Identifier: Apache-2.0
#pragma once
// A daemon's --config file, read before the command line is parsed: TOML (read with toml++; CLI11
// 2.1's own config reader crashed on hostile input such as "rate =[ 0", found by
// tests/fuzz/config_fuzz). One file can configure a whole scenario:
//   eps-c = 0.05                 top-level keys: flags of whichever daemon reads the file
//   [plant]                      a daemon's table: read by that daemon only (hk-plant reads
//   robot = "wheeled"            [plant], hk-controller [controller], hk-monitor [monitor])
//   [controller]
//   learn-controller = 0
//   [experiment]                 deploy/experiment.sh's table (frames, description, signatures)
//   [[schedule]]                 hk-param's requests: step, name, value (a number or a list)
//   step = 4550
//   name = "learn_controller"
//   value = 1
// A key is a flag's long name without "--" (lower-case letters, digits, '-'; '_' read as '-'); a
// value is a string, a number or a boolean. Anything else (arrays or tables inside a daemon's
// table, other table names, a bad key) is refused with the file and the line. Bounds:
// kMaxConfigBytes in all, kMaxConfigEntries flags, kMaxScheduleEntries requests.
// with_config_file() turns argv into argv' = program, the file's flags as "--name=value", then
// the original arguments, so flags on the command line override the file's (with CLI11's
// TakeLast policy).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hk::common {

inline constexpr std::size_t kMaxConfigBytes = 65536;
inline constexpr std::size_t kMaxConfigEntries = 256;
inline constexpr std::size_t kMaxScheduleEntries = 32;  // hk/params' history holds 32

struct ConfigEntry {
  std::string name;   // "eps-c"
  std::string value;  // "0.05"
  std::size_t line = 0;
};

// The flags for the daemon whose table is `section` ("plant", "controller", "monitor"; "": the
// top level only). Throws std::runtime_error "WHERE line K: ..." on the first problem.
std::vector<ConfigEntry> parse_config_text(std::string_view text, const std::string& where,
                                           std::string_view section = "");

// One [[schedule]] entry: at `step` (-1: at once) set `name` to `values` (one for a table
// parameter, several for C and h).
struct ScheduleEntry {
  std::int64_t step = -1;
  std::string name;
  std::vector<double> values;
  std::size_t line = 0;
};
std::vector<ScheduleEntry> parse_schedule_text(std::string_view text, const std::string& where);

// [experiment]'s value of `key` as text ("" when absent): numbers and strings as they are,
// arrays of strings joined by single spaces.
std::string experiment_value(std::string_view text, const std::string& where, std::string_view key);

// argv with the flags of the file named by --config FILE (or --config=FILE) put first; argv as
// it is when there is no --config. `section` is the daemon's table. Throws std::runtime_error
// naming the file and line, also for a key that `known` (when given) does not know:
// "c.toml line 3: unknown key 'eps_x'".
std::vector<std::string> with_config_file(
    int argc, const char* const* argv,
    const std::function<bool(const std::string&)>& known = nullptr, std::string_view section = "");

}  // namespace hk::common
