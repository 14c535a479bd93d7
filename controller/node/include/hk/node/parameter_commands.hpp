// SPDX-License-Identifier: Apache-2.0
#pragma once
// What hk-param sends: requests on hk/params built from command-line words or a schedule file,
// and the words it prints for an answer. Pure (no participant): tested in tests/idl.
//
// A schedule file (FILE.toml: a scenario's [[schedule]] tables; else lines) holds one
// "[@STEP] NAME VALUE" a line; '#' starts a comment, blank lines are
// skipped. A name may be spelt with dashes (eps-c, as the flags are) or underscores (eps_c). A
// VALUE is a number, or for C and h a comma-separated list (row-major).

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

#include "params.h"

namespace hk::node {

// "eps-c" -> "eps_c".
std::string wire_name(std::string name);

// Comma-separated decimal numbers; false (and `out` unspecified) when a field is not one.
bool parse_values(const std::string& text, std::vector<double>& out);

// One set request from NAME and VALUE text. Returns "" or the error.
std::string make_set(const std::string& robot, const std::string& name, const std::string& text,
                     long long at_step, std::uint64_t id, hk::ParameterUpdate& update);

// The requests of a schedule, with ids first_id, first_id + 1, ... Returns "" or the error,
// naming `source` and the line ("plan.txt:3: expected [@STEP] NAME VALUE").
std::string read_schedule(std::istream& in, const std::string& source, const std::string& robot,
                          std::uint64_t first_id, std::vector<hk::ParameterUpdate>& out);

// The same from a scenario's TOML text: its [[schedule]] tables (hk/common/config_file.hpp).
std::string read_toml_schedule(const std::string& text, const std::string& source,
                               const std::string& robot, std::uint64_t first_id,
                               std::vector<hk::ParameterUpdate>& out);

// hk-param apply: the schedule file at `path`, a scenario's TOML when it ends in ".toml", else
// one "[@STEP] NAME VALUE" a line. Read with a bound (kMaxConfigBytes: a FIFO or /dev/zero named
// as the file cannot grow the memory). Returns "" or the error.
std::string read_schedule_file(const std::string& path, const std::string& robot,
                               std::uint64_t first_id, std::vector<hk::ParameterUpdate>& out);

// "applied", "scheduled", "rejected (out of range)", ...
const char* result_name(hk::ParameterResult result);
bool accepted(hk::ParameterResult result);

}  // namespace hk::node
