// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <algorithm>

#include "hk/common/robot_name.hpp"

namespace hk::common {

bool WriterPartitions::discovered(const WriterGuid& writer,
                                  const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0) {
    narrow_locked(writer, partitions);
    return true;
  }
  int of_participant = 0;
  for (const auto& [guid, p] : writers_) of_participant += same_participant(guid, writer) ? 1 : 0;
  if (writers_.size() >= capacity_ || of_participant >= kMaxPerParticipant ||
      partitions.size() > kMaxPartitions) {
    ++refused_;
    return false;
  }
  std::vector<std::string> kept;
  bool any_robot = false;
  for (const std::string& p : partitions) {
    if (!is_robot_name(p) || std::find(kept.begin(), kept.end(), p) != kept.end()) continue;
    any_robot = true;
    const auto count = of_robot_.find(p);
    if (count == of_robot_.end() || count->second < kMaxPerRobot) kept.push_back(p);
  }
  if (any_robot && kept.empty()) {
    ++refused_;
    return false;
  }
  for (const std::string& p : kept) ++of_robot_[p];
  writers_.emplace(writer, std::move(kept));
  return true;
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return;
  for (const std::string& p : found->second) forget(p);
  writers_.erase(found);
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
  return narrow_locked(writer, partitions);
}

// Keeps of a known writer's record only the partitions also in `partitions`: it never widens.
bool WriterPartitions::narrow_locked(const WriterGuid& writer,
                                     const std::vector<std::string>& partitions) {
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  auto& known = found->second;
  const auto gone = std::remove_if(known.begin(), known.end(), [&](const std::string& p) {
    return std::find(partitions.begin(), partitions.end(), p) == partitions.end();
  });
  for (auto p = gone; p != known.end(); ++p) forget(*p);
  known.erase(gone, known.end());
  return true;
}

void WriterPartitions::forget(const std::string& robot) {
  const auto count = of_robot_.find(robot);
  if (count != of_robot_.end() && --count->second == 0) of_robot_.erase(count);
}

std::size_t WriterPartitions::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writers_.size();
}

std::uint64_t WriterPartitions::refused_writers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refused_;
}

std::string WriterPartitions::refusal_note() const {
  const std::uint64_t refused = refused_writers();
  if (refused == 0) return "";
  return "; " + std::to_string(refused) +
         " writers were refused by the bounds of the table of writers (per robot " +
         std::to_string(kMaxPerRobot) + ", per participant " + std::to_string(kMaxPerParticipant) +
         ", " + std::to_string(capacity_) + " in all)";
}

}  // namespace hk::common
