// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/sensor_log.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "hk/common/robot_name.hpp"

namespace hk::controller {
namespace {

std::string_view trim(std::string_view s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool digit(char c) { return c >= '0' && c <= '9'; }

// [+-]? (digits (. digits?)? | . digits) ([eE] [+-]? digits)?
bool is_decimal(std::string_view s) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t start = i;
    while (i < s.size() && digit(s[i])) ++i;
    return i - start;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

double parse_value(std::string_view field, std::size_t column, std::size_t line) {
  const std::string where = "value " + std::to_string(column);
  if (field.empty()) throw SensorLogError(line, where + " is empty");
  const std::string quoted = "'" + hk::common::log_excerpt(field, 32) + "'";
  if (!is_decimal(field)) {
    std::string word;
    for (char c : field.substr(field[0] == '+' || field[0] == '-' ? 1 : 0, 9)) {
      word += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    }
    const bool non_finite = word == "nan" || word == "inf" || word == "infinity";
    throw SensorLogError(
        line, where + " " + quoted + (non_finite ? " is not a finite number" : " is not a number"));
  }
  char text[128];
  if (field.size() >= sizeof text) {
    throw SensorLogError(line, where + " " + quoted + " has more than 127 characters");
  }
  field.copy(text, field.size());
  text[field.size()] = '\0';
  errno = 0;
  const double v = std::strtod(text, nullptr);
  if (!std::isfinite(v))
    throw SensorLogError(line, where + " " + quoted + " is not a finite number");
  if (errno == ERANGE && v == 0.0) {  // subnormals (also ERANGE in glibc) are kept
    throw SensorLogError(line, where + " " + quoted + " is too small for a double (underflow)");
  }
  return v;
}

}  // namespace

SensorLogReader::SensorLogReader(std::istream& in, int max_columns)
    : in_(in), max_columns_(max_columns) {}

// The next line into text_, at most kMaxLineBytes of it (longer lines are refused unread).
bool SensorLogReader::read_line() {
  buffer_.resize(kMaxLineBytes + 1);
  in_.getline(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  const auto got = static_cast<std::size_t>(in_.gcount());
  if (in_.fail() && !in_.eof() && !in_.bad()) {
    throw SensorLogError(line_ + 1, "longer than " + std::to_string(kMaxLineBytes) + " bytes");
  }
  if (got == 0 && in_.eof()) return false;
  if (in_.bad()) return false;
  text_.assign(buffer_.data(), got > 0 && !in_.eof() ? got - 1 : got);  // gcount counts the '\n'
  in_.clear(in_.rdstate() & std::ios::eofbit);
  return true;
}

bool SensorLogReader::next(Eigen::VectorXd& row) {
  while (read_line()) {
    ++line_;
    const std::string_view content = trim(text_);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<std::string_view> fields = split_fields(content);
    const int count = static_cast<int>(fields.size());
    if (columns_ == 0) {
      if (count > max_columns_) {
        throw SensorLogError(line_, std::to_string(count) + " values, more than the " +
                                        std::to_string(max_columns_) + " sensors supported");
      }
      columns_ = count;
      first_row_line_ = line_;
      row.resize(count);
    } else if (count != columns_) {
      throw SensorLogError(line_, "expected " + std::to_string(columns_) + " values (as on line " +
                                      std::to_string(first_row_line_) + "), found " +
                                      std::to_string(count));
    }
    for (int i = 0; i < count; ++i) {
      row(i) =
          parse_value(fields[static_cast<std::size_t>(i)], static_cast<std::size_t>(i) + 1, line_);
    }
    return true;
  }
  if (in_.bad()) throw SensorLogError(line_, "the input could not be read");
  return false;
}

void write_sensor_log_row(std::FILE* out, const double* x, int sensors) {
  for (int i = 0; i < sensors; ++i) std::fprintf(out, i == 0 ? "%.17g" : ",%.17g", x[i]);
  std::fputc('\n', out);
}

}  // namespace hk::controller
