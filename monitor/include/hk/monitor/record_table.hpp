// SPDX-License-Identifier: Apache-2.0
#pragma once
// A CSV file of the monitor's records (robot_records.hpp) read back as columns: a header line of
// names, then rows of numbers; blank lines (the spectrogram block separators) are skipped.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <map>
#include <string>
#include <vector>

namespace hk::monitor {

class RecordTable {
 public:
  // The most columns a header may name (state.csv of 20 x 20 matrices has about 850).
  static constexpr std::size_t kMaxColumns = 4096;
  // The longest line (4096 columns of 20 characters and more), and the largest file load()
  // reads (an hour's pose.csv at 50 Hz is about 30 MB; a 20-motor snake's state.csv at 1 kHz for
  // ten minutes about 1 GB).
  static constexpr std::size_t kMaxLineBytes = 1 << 20;
  static constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{2} << 30;
  // Throws std::runtime_error naming the file and line on a missing file, a ragged row or text,
  // a value that is not finite (the records hold finite numbers only), a line over
  // kMaxLineBytes, a file over kMaxFileBytes or not a regular file (a FIFO has no size), or more
  // than kMaxColumns names. Memory: about 8 bytes a number read.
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
