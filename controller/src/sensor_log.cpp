#include "hk/controller/sensor_log.hpp"

#include <cmath>
#include <cstdlib>
#include <string_view>
#include <vector>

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

double parse_value(std::string_view field, std::size_t column, std::size_t line) {
  const std::string where = "value " + std::to_string(column);
  if (field.empty()) throw SensorLogError(line, where + " is empty");
  const std::string text(field);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) {
    throw SensorLogError(line, where + " '" + text + "' is not a number");
  }
  if (!std::isfinite(v)) {
    throw SensorLogError(line, where + " '" + text + "' is not a finite number");
  }
  return v;
}

}  // namespace

SensorLogReader::SensorLogReader(std::istream& in, int max_columns)
    : in_(in), max_columns_(max_columns) {}

bool SensorLogReader::next(Eigen::VectorXd& row) {
  while (std::getline(in_, text_)) {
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

}  // namespace hk::controller
