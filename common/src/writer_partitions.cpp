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
  for (const std::string& p : partitions) {
    if (is_robot_name(p)) kept.push_back(p);
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  if (kept.empty()) return false;
  writers_.emplace(writer, std::move(kept));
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
  return narrow_locked(writer, partitions);
}

// Keeps of a known writer's record only the partitions also in `partitions`: it never widens.
bool WriterPartitions::narrow_locked(const WriterGuid& writer,
                                     const std::vector<std::string>& partitions) {
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  auto& known = found->second;
  known.erase(std::remove_if(known.begin(), known.end(),
                             [&](const std::string& p) {
                               return std::find(partitions.begin(), partitions.end(), p) ==
                                      partitions.end();
                             }),
              known.end());
  return true;
}

std::size_t WriterPartitions::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writers_.size();
}

std::uint64_t WriterPartitions::refused_writers() const { return refused_.load(); }

const char* WriterPartitions::refusal_note() const {
  return refused_.load() == 0 ? ""
                              : "; or it was refused by the bounds of the table of writers "
                                "(writer_partitions.hpp)";
}

}  // namespace hk::common
