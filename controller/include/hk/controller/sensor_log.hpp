#pragma once
// Reader of recorded sensor logs (hk-replay's input): one row per step of n comma-separated
// numbers. Lines whose first non-blank character is '#' and blank lines are skipped; spaces,
// tabs and a trailing '\r' around fields are ignored. Every row must have the first row's length;
// every value must be a finite number.

#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>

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
  std::istream& in_;
  int max_columns_;
  int columns_ = 0;
  std::size_t line_ = 0;
  std::size_t first_row_line_ = 0;
  std::string text_;
};

}  // namespace hk::controller
