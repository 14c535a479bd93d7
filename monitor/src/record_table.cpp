// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/record_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hk::monitor {

namespace {

// std::getline with a bound: false at the end of the stream; throws on a line over `limit`.
bool bounded_line(std::istream& in, std::string& line, std::size_t limit, const std::string& path,
                  int number) {
  line.clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') return true;
    if (line.size() >= limit) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": a line over " +
                               std::to_string(limit) + " bytes");
    }
    line.push_back(static_cast<char>(c));
  }
  return !line.empty();
}

}  // namespace

RecordTable RecordTable::load(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::runtime_error("cannot read " + path + ": not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (error) throw std::runtime_error("cannot read " + path + ": " + error.message());
  if (size > kMaxFileBytes) {
    throw std::runtime_error(path + ": " + std::to_string(size) + " bytes, more than " +
                             std::to_string(kMaxFileBytes) + " a record may hold");
  }
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return parse(in, path);
}

RecordTable RecordTable::parse(std::istream& in, const std::string& path) {
  RecordTable t;
  t.path_ = path;
  std::string line;
  if (!bounded_line(in, line, kMaxLineBytes, path, 1)) {
    throw std::runtime_error(path + ": empty file");
  }
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) {
    if (t.names_.size() >= kMaxColumns) {
      throw std::runtime_error(path + ": more than " + std::to_string(kMaxColumns) + " columns");
    }
    t.index_[name] = t.names_.size();
    t.names_.push_back(name);
  }
  t.columns_.resize(t.names_.size());
  int number = 1;
  while (bounded_line(in, line, kMaxLineBytes, path, number + 1)) {
    ++number;
    if (line.empty()) continue;
    std::size_t column = 0;
    const char* p = line.c_str();
    while (true) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || column >= t.names_.size() || (*end != ',' && *end != '\0')) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " +
                                 std::to_string(t.names_.size()) + " numbers");
      }
      if (!std::isfinite(v)) {
        throw std::runtime_error(path + ":" + std::to_string(number) + ": '" +
                                 std::string(p, std::min<std::size_t>(end - p, 32)) +
                                 "' is not a finite number");
      }
      t.columns_[column++].push_back(v);
      if (*end == '\0') break;
      p = end + 1;
    }
    if (column != t.names_.size()) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(column) +
                               " values, the header has " + std::to_string(t.names_.size()));
    }
    ++t.rows_;
  }
  return t;
}

const std::vector<double>& RecordTable::column(const std::string& name) const {
  const auto found = index_.find(name);
  if (found == index_.end()) throw std::runtime_error(path_ + ": no column '" + name + "'");
  return columns_[found->second];
}

}  // namespace hk::monitor
