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
  auto kept = std::stable_partition(known.begin(), known.end(), [&](const std::string& p) {
    return std::find(partitions.begin(), partitions.end(), p) != partitions.end();
  });
  std::vector<std::string> dropped(std::make_move_iterator(kept),
                                   std::make_move_iterator(known.end()));
  known.erase(kept, known.end());
  return dropped;
}

template <typename Map, typename Key>
void decrement(Map& counts, const Key& key) {
  const auto found = counts.find(key);
  if (found != counts.end() && --found->second <= 0) counts.erase(found);
}

template <typename Map, typename Key>
int count_of(const Map& counts, const Key& key) {
  const auto found = counts.find(key);
  return found == counts.end() ? 0 : found->second;
}

}  // namespace

WriterPartitions::Participant WriterPartitions::participant_of(const WriterGuid& writer) {
  Participant p{};
  std::copy(writer.begin(), writer.begin() + 12, p.begin());
  return p;
}

bool WriterPartitions::discovered(const WriterGuid& writer,
                                  const std::vector<std::string>& partitions) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0 || candidates_.count(writer) != 0) {
    return narrow_locked(writer, partitions);
  }
  if (partitions.size() > kMaxPartitions ||
      count_of(candidates_of_, participant_of(writer)) >= kMaxPerParticipant) {
    refuse();
    return false;
  }
  std::vector<std::string> robots = robot_names_of(partitions);
  if (robots.empty()) return false;
  add_candidate_locked(writer, std::move(robots), 0);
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
    erase_matched_locked(found);
    retry_locked();
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    erase_candidate_locked(found);
  }
}

void WriterPartitions::matched(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    ++found->second.matches;
    return;
  }
  const auto found = candidates_.find(writer);
  if (found == candidates_.end()) return;  // not recorded at its discovery
  if (found->second.matches++ == 0) ++waiting_;
  charge_locked(found);
}

void WriterPartitions::unmatched(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    if (--found->second.matches > 0) return;
    std::vector<std::string> robots = found->second.robots;
    erase_matched_locked(found);
    add_candidate_locked(writer, std::move(robots), 0);
    retry_locked();
    return;
  }
  if (const auto found = candidates_.find(writer);
      found != candidates_.end() && found->second.matches > 0) {
    if (--found->second.matches == 0) --waiting_;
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

// Keeps of a known writer's record only the partitions also in `partitions`: it never widens. A
// record left with no robot is forgotten.
bool WriterPartitions::narrow_locked(const WriterGuid& writer,
                                     const std::vector<std::string>& partitions) {
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    const std::vector<std::string> dropped = keep_only(found->second.robots, partitions);
    uncharge_locked(dropped);
    if (found->second.robots.empty()) erase_matched_locked(found);
    if (!dropped.empty()) retry_locked();
    return true;
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    keep_only(found->second.robots, partitions);
    if (found->second.robots.empty()) erase_candidate_locked(found);
    return true;
  }
  return false;
}

void WriterPartitions::add_candidate_locked(const WriterGuid& writer,
                                            std::vector<std::string> robots, int matches) {
  if (robots.empty()) return;
  if (candidates_.size() >= capacity_ && !by_age_.empty()) {
    erase_candidate_locked(candidates_.find(by_age_.begin()->second));
    refuse();
  }
  const std::uint64_t order = next_order_++;
  candidates_.emplace(writer, Candidate{std::move(robots), order, matches, false});
  by_age_.emplace(order, writer);
  ++candidates_of_[participant_of(writer)];
  if (matches > 0) ++waiting_;
}

void WriterPartitions::erase_candidate_locked(std::map<WriterGuid, Candidate>::iterator found) {
  if (found == candidates_.end()) return;
  if (found->second.matches > 0) --waiting_;
  by_age_.erase(found->second.order);
  decrement(candidates_of_, participant_of(found->first));
  candidates_.erase(found);
}

bool WriterPartitions::charge_locked(std::map<WriterGuid, Candidate>::iterator found) {
  Candidate& c = found->second;
  const Participant participant = participant_of(found->first);
  std::vector<std::string> robots;
  for (const std::string& r : c.robots) {
    if (count_of(per_robot_, r) < kMaxPerRobot) robots.push_back(r);
  }
  const bool fits = !robots.empty() && writers_.size() < capacity_ &&
                    count_of(matched_of_, participant) < kMaxPerParticipant &&
                    entries_ + robots.size() <= kMaxPartitionEntries;
  if (!fits) {
    if (!c.refused) refuse();
    c.refused = true;
    return false;
  }
  if (robots.size() != c.robots.size() && !c.refused) refuse();  // some robots' quotas are full
  const WriterGuid writer = found->first;
  const int matches = c.matches;
  erase_candidate_locked(found);
  for (const std::string& r : robots) ++per_robot_[r];
  entries_ += robots.size();
  ++matched_of_[participant];
  writers_.emplace(writer, Matched{std::move(robots), matches});
  most_ = std::max(most_, writers_.size());
  return true;
}

void WriterPartitions::erase_matched_locked(std::map<WriterGuid, Matched>::iterator found) {
  uncharge_locked(found->second.robots);
  decrement(matched_of_, participant_of(found->first));
  writers_.erase(found);
}

void WriterPartitions::uncharge_locked(const std::vector<std::string>& robots) {
  for (const std::string& r : robots) decrement(per_robot_, r);
  entries_ -= std::min(entries_, robots.size());
}

void WriterPartitions::retry_locked() {
  if (waiting_ == 0) return;
  for (auto age = by_age_.begin(); age != by_age_.end() && waiting_ > 0;) {
    const auto found = candidates_.find(age->second);
    ++age;  // charging erases the candidate's entry
    if (found != candidates_.end() && found->second.matches > 0) charge_locked(found);
  }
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
