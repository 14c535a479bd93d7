// SPDX-License-Identifier: Apache-2.0
#include "hk/monitor/record_table.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hk::monitor {

RecordTable RecordTable::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return parse(in, path);
}

RecordTable RecordTable::parse(std::istream& in, const std::string& path) {
  RecordTable t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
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
  while (std::getline(in, line)) {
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
