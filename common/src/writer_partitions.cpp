// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <algorithm>

#include "hk/common/robot_name.hpp"

namespace hk::common {

namespace {
// Keeps of `known` only the partitions also in `partitions`: a record never widens.
void narrow(std::vector<std::string>& known, const std::vector<std::string>& partitions) {
  known.erase(std::remove_if(known.begin(), known.end(),
                             [&](const std::string& p) {
                               return std::find(partitions.begin(), partitions.end(), p) ==
                                      partitions.end();
                             }),
              known.end());
}
}  // namespace

bool WriterPartitions::discovered(const WriterGuid& writer,
                                  const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = writers_.find(writer);
  if (found != writers_.end()) {
    narrow(found->second, partitions);
    return true;
  }
  int of_participant = 0;
  for (const auto& [guid, p] : writers_) of_participant += same_participant(guid, writer) ? 1 : 0;
  if (writers_.size() >= capacity_ || of_participant >= kMaxPerParticipant ||
      partitions.size() > kMaxPartitions) {
    ++refused_;
    return false;
  }
  writers_.emplace(writer, partitions);
  return true;
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  writers_.erase(writer);
}

bool WriterPartitions::admits(const WriterGuid& writer, std::string_view robot) const {
  if (!is_robot_name(robot)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  for (const std::string& p : found->second) {
    if (p == robot) return true;
  }
  return false;
}

bool WriterPartitions::narrowed(const WriterGuid& writer,
                                const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  narrow(found->second, partitions);
  return true;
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
