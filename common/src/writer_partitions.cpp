// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <algorithm>

#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

// The partitions that are robot names, sorted, each once (before the lock is taken).
std::vector<std::string> robot_names_of(const std::vector<std::string>& partitions) {
  std::vector<std::string> kept;
  for (const std::string& p : partitions) {
    if (is_robot_name(p)) kept.push_back(p);
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  return kept;
}

// Removes from `known` what is not in `allowed` (both sorted); returns how many were removed and
// appends them to `dropped` when given.
std::size_t keep_only(std::vector<std::string>& known, const std::vector<std::string>& allowed,
                      std::vector<std::string>* dropped) {
  const auto kept = std::stable_partition(known.begin(), known.end(), [&](const std::string& p) {
    return std::binary_search(allowed.begin(), allowed.end(), p);
  });
  const auto n = static_cast<std::size_t>(known.end() - kept);
  if (dropped != nullptr) {
    dropped->insert(dropped->end(), std::make_move_iterator(kept),
                    std::make_move_iterator(known.end()));
  }
  known.erase(kept, known.end());
  return n;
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
  const bool too_many = partitions.size() > kMaxPartitions;
  const std::vector<std::string> robots =
      too_many ? std::vector<std::string>{} : robot_names_of(partitions);
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0 || candidates_.count(writer) != 0) {
    return narrow_locked(writer, robots);
  }
  if (too_many) {
    refuse();
    return false;
  }
  if (robots.empty()) return false;
  return add_candidate_locked(writer, robots, 0);
}

bool WriterPartitions::narrowed(const WriterGuid& writer,
                                const std::vector<std::string>& partitions) {
  // Over the bound, nothing is kept (a QoS change never widens, and none of ours has so many).
  const std::vector<std::string> robots =
      partitions.size() > kMaxPartitions ? std::vector<std::string>{} : robot_names_of(partitions);
  std::lock_guard<std::mutex> lock(mutex_);
  return narrow_locked(writer, robots);
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    erase_matched_locked(found);
    retry_locked();
  }
  erase_candidate_locked(candidates_.find(writer));
}

void WriterPartitions::matched(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    ++found->second.matches;
    return;
  }
  const auto found = candidates_.find(writer);
  if (found == candidates_.end()) return;  // not recorded at its discovery
  if (found->second.matches++ == 0) set_waiting_locked(found, true);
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
    if (--found->second.matches == 0) set_waiting_locked(found, false);
  }
}

bool WriterPartitions::admits(const WriterGuid& writer, std::string_view robot) const {
  if (!is_robot_name(robot)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = writers_.find(writer);
  if (found == writers_.end()) return false;
  const auto& robots = found->second.robots;
  return std::binary_search(robots.begin(), robots.end(), robot, std::less<>());
}

// Keeps of a known writer's record only the robots also in `robots`: it never widens. A record
// left with no robot is forgotten.
bool WriterPartitions::narrow_locked(const WriterGuid& writer,
                                     const std::vector<std::string>& robots) {
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    std::vector<std::string> dropped;
    keep_only(found->second.robots, robots, &dropped);
    uncharge_locked(dropped);
    if (found->second.robots.empty()) erase_matched_locked(found);
    if (!dropped.empty()) retry_locked();
    return true;
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    candidate_entries_ -= keep_only(found->second.robots, robots, nullptr);
    if (found->second.robots.empty()) erase_candidate_locked(found);
    return true;
  }
  return false;
}

bool WriterPartitions::add_candidate_locked(const WriterGuid& writer,
                                            std::vector<std::string> robots, int matches) {
  if (robots.empty()) return false;
  const Participant participant = participant_of(writer);
  if (count_of(candidates_of_, participant) >= kMaxPerParticipant) {
    refuse();
    return false;
  }
  // Make room by forgetting the oldest candidates that are not matched (never one that waits).
  while ((candidates_.size() >= capacity_ ||
          candidate_entries_ + robots.size() > kMaxPartitionEntries) &&
         !by_age_.empty()) {
    erase_candidate_locked(candidates_.find(by_age_.begin()->second));
    refuse();
  }
  if (candidates_.size() >= capacity_ ||
      candidate_entries_ + robots.size() > kMaxPartitionEntries) {
    refuse();
    return false;
  }
  const std::uint64_t order = next_order_++;
  candidate_entries_ += robots.size();
  candidates_.emplace(writer, Candidate{std::move(robots), order, matches, false});
  (matches > 0 ? waiting_ : by_age_).emplace(order, writer);
  ++candidates_of_[participant];
  return true;
}

void WriterPartitions::erase_candidate_locked(Candidates::iterator found) {
  if (found == candidates_.end()) return;
  (found->second.matches > 0 ? waiting_ : by_age_).erase(found->second.order);
  candidate_entries_ -= std::min(candidate_entries_, found->second.robots.size());
  decrement(candidates_of_, participant_of(found->first));
  candidates_.erase(found);
}

void WriterPartitions::set_waiting_locked(Candidates::iterator found, bool waiting) {
  const std::uint64_t order = found->second.order;
  (waiting ? by_age_ : waiting_).erase(order);
  (waiting ? waiting_ : by_age_).emplace(order, found->first);
}

bool WriterPartitions::charge_locked(Candidates::iterator found) {
  Candidate& c = found->second;
  const Participant participant = participant_of(found->first);
  const auto refused = [&] {
    if (!c.refused) refuse();
    c.refused = true;
    return false;
  };
  // The bounds that need no copy first: a retry over many waiting writers stays cheap.
  if (writers_.size() >= capacity_ || count_of(matched_of_, participant) >= kMaxPerParticipant) {
    return refused();
  }
  std::vector<std::string> robots;
  for (const std::string& r : c.robots) {
    if (count_of(per_robot_, r) < kMaxPerRobot) robots.push_back(r);
  }
  if (robots.empty() || entries_ + robots.size() > kMaxPartitionEntries) return refused();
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
  for (auto next = waiting_.begin();
       next != waiting_.end() && writers_.size() < capacity_ && entries_ < kMaxPartitionEntries;) {
    const auto found = candidates_.find(next->second);
    ++next;  // charging erases the candidate's entry
    charge_locked(found);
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
