// SPDX-License-Identifier: Apache-2.0
#pragma once
// A daemon's --config file, read strictly before the command line is parsed (CLI11 2.1's own
// config reader crashed on hostile input such as "rate =[ 0": found by tests/fuzz/config_fuzz).
//   # comment            (also "; comment"; blank lines are skipped)
//   name = value         one flag a line: name is a flag's long name without "--" ([a-z0-9-]+,
//                        "_" read as "-"), value a bare word of [A-Za-z0-9_.+-/:] or a "quoted"
//                        string without quotes or control characters inside
// Anything else (sections, arrays, escapes, a second "=") is refused with the file and the line.
// Bounds: kMaxConfigBytes in all, kMaxConfigEntries lines with a flag.
// with_config_file() turns argv into argv' = program, the file's flags as "--name=value", then
// the original arguments, so flags on the command line override the file's (with CLI11's
// TakeLast policy).

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hk::common {

inline constexpr std::size_t kMaxConfigBytes = 65536;
inline constexpr std::size_t kMaxConfigEntries = 256;

struct ConfigEntry {
  std::string name;   // "eps-c"
  std::string value;  // "0.05"
  std::size_t line = 0;
};

// Throws std::runtime_error "WHERE line K: ..." on the first bad line.
std::vector<ConfigEntry> parse_config_text(std::string_view text, const std::string& where);

// argv with the flags of the file named by --config FILE (or --config=FILE) put first; argv as
// it is when there is no --config. Throws std::runtime_error naming the file and line, also for
// a key that `known` (when given) does not know: "c.toml line 3: unknown key 'eps_x'".
std::vector<std::string> with_config_file(
    int argc, const char* const* argv,
    const std::function<bool(const std::string&)>& known = nullptr);

}  // namespace hk::common
