// SPDX-License-Identifier: Apache-2.0
// A record read back: columns of finite numbers, every line and the file bounded.
#include <catch2/catch.hpp>

#include <sstream>
#include <stdexcept>
#include <string>

#include "hk/monitor/record_table.hpp"

using hk::monitor::RecordTable;

namespace {
std::string refusal(const std::string& text) {
  std::istringstream in(text);
  try {
    RecordTable::parse(in, "test.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("ARecordReadsBackAsColumnsOfFiniteNumbers", "[monitor][records]") {
  std::istringstream in("seq,t,x0\n0,0,0.5\n\n1,0.02,-1e-3\n");
  const RecordTable t = RecordTable::parse(in, "test.csv");
  CHECK(t.rows() == 2);
  CHECK(t.column("x0")[1] == -1e-3);
  CHECK(t.column("t")[1] == 0.02);
}

TEST_CASE("ARecordWithNonFiniteValuesOrHugeLinesIsRefused", "[monitor][records][hostile]") {
  for (const char* bad : {"nan", "-nan", "inf", "-inf", "infinity", "1e999"}) {
    INFO(bad);
    CHECK(refusal(std::string("seq,x0\n0,1\n1,") + bad + "\n").find("test.csv:3") !=
          std::string::npos);
  }
  CHECK(refusal("seq,x0\n0," + std::string(RecordTable::kMaxLineBytes, '1') + "\n")
            .find("a line over") != std::string::npos);
  CHECK(refusal(std::string(RecordTable::kMaxLineBytes + 1, 'a') + "\n").find("test.csv:1") !=
        std::string::npos);
  CHECK(refusal("seq,x0\n0,1").empty());  // a last line without its newline is read
}
