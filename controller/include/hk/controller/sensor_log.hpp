// SPDX-License-Identifier: Apache-2.0
#pragma once
// Recorded sensor logs (hk-replay's input, hk-controller's --record-sensors): one row per step of
// n comma-separated numbers, written with 17 significant digits (write_sensor_log_row). The
// reader skips lines whose first non-blank character is '#' and blank lines, and ignores spaces,
// tabs and a trailing '\r' around fields. Every row must have the first row's length;
// every value must be a decimal number (digits, an optional point and fraction, an optional
// exponent: no hex, no inf or nan) that a double holds (1e-400 and 1e400 are refused). A line may
// be at most kMaxLineBytes long; nothing longer is read into memory. Error messages quote at most
// a short, escaped excerpt of a bad field.

#include <cstddef>
#include <cstdio>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hk::controller {

// Bad input, with the 1-based line number it was found on.
class SensorLogError : public std::runtime_error {
 public:
  SensorLogError(std::size_t line, const std::string& message)
      : std::runtime_error("line " + std::to_string(line) + ": " + message), line_(line) {}
  std::size_t line() const { return line_; }

 private:
  std::size_t line_;
};

class SensorLogReader {
 public:
  static constexpr std::size_t kMaxLineBytes = 65536;

  // `max_columns` bounds n (rows longer than that are rejected).
  SensorLogReader(std::istream& in, int max_columns);

  // Reads the next row into `row`: on the first row `row` is resized to its length n, later rows
  // must have n values. Returns false at the end of the input. Throws SensorLogError.
  bool next(Eigen::VectorXd& row);

  // n, or 0 before the first row.
  int columns() const { return columns_; }
  // Line number of the row last returned.
  std::size_t line() const { return line_; }

 private:
  bool read_line();

  std::istream& in_;
  int max_columns_;
  int columns_ = 0;
  std::size_t line_ = 0;
  std::size_t first_row_line_ = 0;
  std::string text_;
  std::vector<char> buffer_;
};

// One row: x[0..sensors) with 17 significant digits, comma-separated, then a newline.
void write_sensor_log_row(std::FILE* out, const double* x, int sensors);

}  // namespace hk::controller
