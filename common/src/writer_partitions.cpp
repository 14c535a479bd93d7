#include "hk/common/writer_partitions.hpp"

#include <fnmatch.h>

#include "hk/common/robot_name.hpp"

namespace hk::common {

namespace {

// A robot name has no pattern characters and fits a small buffer: fnmatch needs a C string.
bool as_c_string(std::string_view robot, char (&name)[kRobotNameMax + 1]) {
  if (!is_robot_name(robot)) return false;
  robot.copy(name, robot.size());
  name[robot.size()] = '\0';
  return true;
}

}  // namespace

bool WriterPartitions::matches(const Writer& w, const char* robot) {
  for (const std::string& pattern : w.partitions) {
    if (::fnmatch(pattern.c_str(), robot, 0) == 0) return true;
  }
  return false;
}

bool WriterPartitions::discovered(const WriterGuid& writer, const std::string& topic,
                                  const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = writers_.find(writer);
  if (found != writers_.end()) {
    found->second = Writer{topic, partitions};
    return true;
  }
  if (writers_.size() >= capacity_) {
    ++refused_;
    return false;
  }
  writers_.emplace(writer, Writer{topic, partitions});
  return true;
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_.erase(writer);
}

bool WriterPartitions::admits(const WriterGuid& writer, std::string_view robot) const {
  char name[kRobotNameMax + 1];
  if (!as_c_string(robot, name)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = writers_.find(writer);
  return found != writers_.end() && matches(found->second, name);
}

int WriterPartitions::writers_for(std::string_view topic, std::string_view robot) const {
  char name[kRobotNameMax + 1];
  if (!as_c_string(robot, name)) return 0;
  std::lock_guard<std::mutex> lock(mutex_);
  int count = 0;
  for (const auto& [guid, w] : writers_) {
    if (w.topic == topic && matches(w, name)) ++count;
  }
  return count;
}

std::size_t WriterPartitions::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writers_.size();
}

std::uint64_t WriterPartitions::refused_writers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

}  // namespace hk::common
