// SPDX-License-Identifier: Apache-2.0
#pragma once
// A CSV file of the monitor's records (robot_records.hpp) read back as columns: a header line of
// names, then rows of numbers; blank lines (the spectrogram block separators) are skipped.

#include <cstddef>
#include <istream>
#include <map>
#include <string>
#include <vector>

namespace hk::monitor {

class RecordTable {
 public:
  // The most columns a header may name (state.csv of 20 x 20 matrices has about 850).
  static constexpr std::size_t kMaxColumns = 4096;
  // Throws std::runtime_error naming the file and line on a missing file, a ragged row or text,
  // or more than kMaxColumns names. Memory: about 8 bytes a number read.
  static RecordTable load(const std::string& path);
  // The same from a stream; `name` names it in errors (fuzzed: tests/fuzz/record_table_fuzz.cpp).
  static RecordTable parse(std::istream& in, const std::string& name);

  std::size_t rows() const { return rows_; }
  bool has(const std::string& name) const { return index_.count(name) != 0; }
  // Throws std::runtime_error naming the file when the column is missing.
  const std::vector<double>& column(const std::string& name) const;
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::string path_;
  std::vector<std::string> names_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

}  // namespace hk::monitor
