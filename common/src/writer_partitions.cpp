// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <algorithm>

#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

std::vector<std::string> robot_names_of(const std::vector<std::string>& partitions) {
  std::vector<std::string> kept;
  for (const std::string& p : partitions) {
    if (is_robot_name(p)) kept.push_back(p);
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

// Removes from `known` what is not in `partitions`; returns what was removed.
std::vector<std::string> keep_only(std::vector<std::string>& known,
                                   const std::vector<std::string>& partitions) {
  std::vector<std::string> dropped;
  auto kept = std::stable_partition(known.begin(), known.end(), [&](const std::string& p) {
    return std::find(partitions.begin(), partitions.end(), p) != partitions.end();
  });
  dropped.assign(std::make_move_iterator(kept), std::make_move_iterator(known.end()));
  known.erase(kept, known.end());
  return dropped;
}

}  // namespace

bool WriterPartitions::discovered(const WriterGuid& writer,
                                  const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0 || candidates_.count(writer) != 0) {
    narrow_locked(writer, partitions);
    return true;
  }
  const auto pending = pending_.find(writer);
  const int matches = pending == pending_.end() ? 0 : pending->second;
  if (pending != pending_.end()) pending_.erase(pending);
  if (partitions.size() > kMaxPartitions) {
    refuse();
    return false;
  }
  std::vector<std::string> robots = robot_names_of(partitions);
  if (robots.empty()) return false;
  if (matches > 0) return charge_locked(writer, std::move(robots), matches);
  add_candidate_locked(writer, std::move(robots));
  return true;
}

bool WriterPartitions::narrowed(const WriterGuid& writer,
                                const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  return narrow_locked(writer, partitions);
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    uncharge_locked(found->second.robots);
    writers_.erase(found);
  }
  candidates_.erase(writer);
  pending_.erase(writer);
}

void WriterPartitions::matched(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    ++found->second.matches;
    return;
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    std::vector<std::string> robots = std::move(found->second.robots);
    candidates_.erase(found);
    charge_locked(writer, std::move(robots), 1);
    return;
  }
  if (const auto found = pending_.find(writer); found != pending_.end()) {
    ++found->second;
    return;
  }
  if (pending_.size() >= capacity_) {
    refuse();
    return;
  }
  pending_.emplace(writer, 1);
}

void WriterPartitions::unmatched(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    if (--found->second.matches > 0) return;
    std::vector<std::string> robots = std::move(found->second.robots);
    uncharge_locked(robots);
    writers_.erase(found);
    if (!robots.empty()) add_candidate_locked(writer, std::move(robots));
    return;
  }
  if (const auto found = pending_.find(writer); found != pending_.end()) {
    if (--found->second <= 0) pending_.erase(found);
  }
}

bool WriterPartitions::admits(const WriterGuid& writer, std::string_view robot) const {
  if (!is_robot_name(robot)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  for (const std::string& p : found->second.robots) {
    if (p == robot) return true;
  }
  return false;
}

// Keeps of a known writer's record only the partitions also in `partitions`: it never widens.
bool WriterPartitions::narrow_locked(const WriterGuid& writer,
                                     const std::vector<std::string>& partitions) {
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    uncharge_locked(keep_only(found->second.robots, partitions));
    return true;
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    keep_only(found->second.robots, partitions);
    return true;
  }
  return false;
}

void WriterPartitions::add_candidate_locked(const WriterGuid& writer,
                                            std::vector<std::string> robots) {
  if (candidates_.size() >= capacity_ && !candidates_.empty()) {
    // Forget the oldest candidate of the participant holding the most.
    std::map<WriterGuid, std::size_t> of_participant;
    WriterGuid busiest{};
    std::size_t most = 0;
    for (const auto& [guid, c] : candidates_) {
      WriterGuid prefix = guid;
      std::fill(prefix.begin() + 12, prefix.end(), 0);
      const std::size_t n = ++of_participant[prefix];
      if (n > most) {
        most = n;
        busiest = prefix;
      }
    }
    auto oldest = candidates_.end();
    for (auto it = candidates_.begin(); it != candidates_.end(); ++it) {
      if (same_participant(it->first, busiest) &&
          (oldest == candidates_.end() || it->second.order < oldest->second.order)) {
        oldest = it;
      }
    }
    candidates_.erase(oldest);
    refuse();
  }
  candidates_.emplace(writer, Candidate{std::move(robots), next_order_++});
}

bool WriterPartitions::charge_locked(const WriterGuid& writer, std::vector<std::string> robots,
                                     int matches) {
  int of_participant = 0;
  for (const auto& [guid, w] : writers_) of_participant += same_participant(guid, writer) ? 1 : 0;
  const std::size_t before = robots.size();
  robots.erase(std::remove_if(robots.begin(), robots.end(),
                              [this](const std::string& r) {
                                const auto found = per_robot_.find(r);
                                return found != per_robot_.end() && found->second >= kMaxPerRobot;
                              }),
               robots.end());
  if (robots.size() != before) refuse();
  if (robots.empty() || writers_.size() >= capacity_ || of_participant >= kMaxPerParticipant ||
      entries_ + robots.size() > kMaxPartitionEntries) {
    if (robots.size() == before) refuse();
    return false;
  }
  for (const std::string& r : robots) ++per_robot_[r];
  entries_ += robots.size();
  writers_.emplace(writer, Matched{std::move(robots), matches});
  most_ = std::max(most_, writers_.size());
  return true;
}

void WriterPartitions::uncharge_locked(const std::vector<std::string>& robots) {
  for (const std::string& r : robots) {
    const auto found = per_robot_.find(r);
    if (found == per_robot_.end()) continue;
    if (--found->second <= 0) per_robot_.erase(found);
  }
  entries_ -= std::min(entries_, robots.size());
}

std::size_t WriterPartitions::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return writers_.size();
}

std::size_t WriterPartitions::most_matched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return most_;
}

std::size_t WriterPartitions::candidates() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return candidates_.size();
}

std::uint64_t WriterPartitions::refused_writers() const { return refused_.load(); }

const char* WriterPartitions::refusal_note() const {
  return refused_.load() == 0 ? ""
                              : "; or it was refused by the bounds of the table of writers "
                                "(writer_partitions.hpp)";
}

}  // namespace hk::common
