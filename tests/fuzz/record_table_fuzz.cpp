// SPDX-License-Identifier: Apache-2.0
// libFuzzer: the records' CSV reader (RecordTable, which hk-signatures and hk-experiment's
// --replay-motors read) on arbitrary bytes. It must either throw std::runtime_error or give one
// column per field of the header, each of rows() values, rows() being the count of the input's
// non-blank lines after the header (counted here independently), and no more than kMaxColumns.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hk/monitor/record_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  try {
    const auto table = hk::monitor::RecordTable::parse(in, "fuzz");
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    std::size_t fields = line.empty() ? 0 : 1, rows = 0;
    for (const char c : line) fields += c == ',';
    if (!line.empty() && line.back() == ',') --fields;  // getline drops a trailing empty field
    while (std::getline(lines, line)) rows += !line.empty();
    if (table.names().size() != fields || table.rows() != rows ||
        fields > hk::monitor::RecordTable::kMaxColumns) {
      std::abort();
    }
    for (const auto& name : table.names()) {
      if (table.column(name).size() != table.rows()) std::abort();
    }
  } catch (const std::runtime_error&) {
  }
  return 0;
}
