// SPDX-License-Identifier: Apache-2.0
#include "hk/common/writer_partitions.hpp"

#include <algorithm>
#include <iterator>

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
                                  const std::vector<std::string>& partitions, std::uint8_t topic) {
  const bool too_many = partitions.size() > kMaxPartitions;
  const std::vector<std::string> robots =
      too_many ? std::vector<std::string>{} : robot_names_of(partitions);
  std::lock_guard<std::mutex> lock(mutex_);
  if (writers_.count(writer) != 0 || candidates_.count(writer) != 0) {
    if (topic_of_locked(writer) == topic) return narrow_locked(writer, robots);
    forget_locked(writer);
    topic_moves_.fetch_add(1, std::memory_order_relaxed);
  }
  if (too_many) {
    refuse();
    return false;
  }
  if (robots.empty()) return false;
  return add_candidate_locked(writer, robots, topic, 0);
}

bool WriterPartitions::narrowed(const WriterGuid& writer,
                                const std::vector<std::string>& partitions, std::uint8_t topic) {
  // Over the bound, nothing is kept (a QoS change never widens, and none of ours has so many).
  const std::vector<std::string> robots =
      partitions.size() > kMaxPartitions ? std::vector<std::string>{} : robot_names_of(partitions);
  std::lock_guard<std::mutex> lock(mutex_);
  const int known_topic = topic_of_locked(writer);
  if (known_topic >= 0 && known_topic != topic) {
    forget_locked(writer);
    topic_moves_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return narrow_locked(writer, robots);
}

void WriterPartitions::removed(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  forget_locked(writer);
}

void WriterPartitions::announced_elsewhere(const WriterGuid& writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (topic_of_locked(writer) < 0) return;
  forget_locked(writer);
  topic_moves_.fetch_add(1, std::memory_order_relaxed);
}

void WriterPartitions::forget_locked(const WriterGuid& writer) {
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    erase_matched_locked(found);
    retry_locked();
  }
  erase_candidate_locked(candidates_.find(writer));
}

int WriterPartitions::topic_of_locked(const WriterGuid& writer) const {
  if (const auto found = writers_.find(writer); found != writers_.end()) {
    return found->second.topic;
  }
  if (const auto found = candidates_.find(writer); found != candidates_.end()) {
    return found->second.topic;
  }
  return -1;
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
    // A candidate again, with every robot it names: those it was refused for a full quota too.
    std::vector<std::string> robots;
    std::merge(found->second.robots.begin(), found->second.robots.end(),
               found->second.pending.begin(), found->second.pending.end(),
               std::back_inserter(robots));
    const bool refused = found->second.refused;
    const std::uint8_t topic = found->second.topic;
    erase_matched_locked(found);
    add_candidate_locked(writer, std::move(robots), topic, 0, refused);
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
    std::vector<std::string> dropped, dropped_pending;
    keep_only(found->second.robots, robots, &dropped);
    keep_only(found->second.pending, robots, &dropped_pending);
    const std::uint8_t topic = found->second.topic;
    forget_pending_locked(found->first, found->second.order, topic, dropped_pending);
    release_locked(topic, dropped);
    if (found->second.robots.empty()) {
      // Left with robots it waits for only: it waits as a whole, matched, like a writer refused
      // every robot it names.
      std::vector<std::string> rest = found->second.pending;
      const int matches = found->second.matches;
      const bool refused = found->second.refused;
      erase_matched_locked(found);
      add_candidate_locked(writer, std::move(rest), topic, matches, refused);
    }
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
                                            std::vector<std::string> robots, std::uint8_t topic,
                                            int matches, bool refused) {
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
  candidates_.emplace(writer, Candidate{std::move(robots), order, matches, refused, topic});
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
  (waiting ? by_age_ : waiting_).erase(found->second.order);
  // A new place in the order: a matched writer waits from its match (when it is refused), which
  // release_locked() compares with the refusals of single robots.
  found->second.order = next_order_++;
  (waiting ? waiting_ : by_age_).emplace(found->second.order, found->first);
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
  const std::uint8_t topic = c.topic;
  const auto has_room = [&](const std::string& r) {
    return count_of(per_robot_, QuotaRef{topic, r}) < kMaxPerRobot;
  };
  std::size_t room = 0;
  for (const std::string& r : c.robots) room += has_room(r);
  if (room == 0 || entries_ + room > kMaxPartitionEntries) return refused();
  // Robots whose quota is full wait in the record (pending), within their own bounds, and are
  // given when room comes back (release_locked()); beyond those bounds they are dropped.
  std::vector<std::string> robots, pending;
  robots.reserve(room);
  for (const std::string& r : c.robots) {
    if (has_room(r)) {
      robots.push_back(r);
    } else if (pending_entries_ + pending.size() < kMaxPendingEntries) {
      const auto queue = pending_.find(QuotaRef{topic, r});
      if (queue == pending_.end() || queue->second.size() < kMaxPendingPerRobot) {
        pending.push_back(r);
      }
    }
  }
  if (robots.size() != c.robots.size()) refused();  // some robots' quotas are full
  const WriterGuid writer = found->first;
  const int matches = c.matches;
  const bool was_refused = c.refused;
  erase_candidate_locked(found);
  for (const std::string& r : robots) ++per_robot_[Quota{topic, r}];
  entries_ += robots.size();
  ++matched_of_[participant];
  const std::uint64_t order = next_order_++;
  for (const std::string& r : pending) pending_[Quota{topic, r}].emplace(order, writer);
  pending_entries_ += pending.size();
  writers_.emplace(
      writer, Matched{std::move(robots), std::move(pending), matches, order, was_refused, topic});
  most_ = std::max(most_, writers_.size());
  return true;
}

void WriterPartitions::erase_matched_locked(std::map<WriterGuid, Matched>::iterator found) {
  Matched& m = found->second;
  const std::uint8_t topic = m.topic;
  forget_pending_locked(found->first, m.order, topic, m.pending);
  m.pending.clear();
  const std::vector<std::string> robots = std::move(m.robots);
  decrement(matched_of_, participant_of(found->first));
  writers_.erase(found);
  release_locked(topic, robots);
}

void WriterPartitions::forget_pending_locked(const WriterGuid& writer, std::uint64_t order,
                                             std::uint8_t topic,
                                             const std::vector<std::string>& robots) {
  for (const std::string& r : robots) {
    const auto waiting = pending_.find(QuotaRef{topic, r});
    if (waiting == pending_.end()) continue;
    if (const auto own = waiting->second.find(order);
        own != waiting->second.end() && own->second == writer) {
      waiting->second.erase(own);
    }
    if (waiting->second.empty()) pending_.erase(waiting);
  }
  pending_entries_ -= std::min(pending_entries_, robots.size());
}

void WriterPartitions::release_locked(std::uint8_t topic, const std::vector<std::string>& robots) {
  entries_ -= std::min(entries_, robots.size());
  for (const std::string& r : robots) {
    const QuotaRef quota{topic, r};
    decrement(per_robot_, quota);
    const auto waiting = pending_.find(quota);
    if (waiting == pending_.end()) continue;
    // The place goes to the matched writer refused this robot longest ago, unless a writer that
    // waits as a whole for want of room and names the robot was refused before it: that one is
    // charged by retry_locked().
    while (!waiting->second.empty() && count_of(per_robot_, quota) < kMaxPerRobot &&
           entries_ < kMaxPartitionEntries &&
           !waits_longer_for_locked(topic, r, waiting->second.begin()->first)) {
      const auto first = waiting->second.begin();
      const auto to = writers_.find(first->second);
      waiting->second.erase(first);
      --pending_entries_;
      if (to == writers_.end()) continue;
      auto& pending = to->second.pending;
      const auto named = std::lower_bound(pending.begin(), pending.end(), r);
      if (named == pending.end() || *named != r) continue;
      pending.erase(named);
      auto& charged = to->second.robots;
      charged.insert(std::lower_bound(charged.begin(), charged.end(), r), r);
      ++per_robot_[Quota{topic, r}];
      ++entries_;
    }
    if (waiting->second.empty()) pending_.erase(waiting);
  }
}

bool WriterPartitions::waits_longer_for_locked(std::uint8_t topic, const std::string& robot,
                                               std::uint64_t order) const {
  if (writers_.size() >= capacity_) return false;  // retry_locked() can charge none of them
  for (auto w = waiting_.begin(); w != waiting_.end() && w->first < order; ++w) {
    const auto c = candidates_.find(w->second);
    // Only one that retry_locked() could charge now: one held back by its own participant's
    // bound must not keep the robot's place from the writers waiting for it.
    if (c != candidates_.end() && c->second.topic == topic &&
        count_of(matched_of_, participant_of(c->first)) < kMaxPerParticipant &&
        std::binary_search(c->second.robots.begin(), c->second.robots.end(), robot)) {
      return true;
    }
  }
  return false;
}

void WriterPartitions::retry_locked() {
  for (auto next = waiting_.begin();
       next != waiting_.end() && writers_.size() < capacity_ && entries_ < kMaxPartitionEntries;) {
    const auto found = candidates_.find(next->second);
    ++next;  // charging erases the candidate's entry
    charge_locked(found);
  }
}

bool WriterPartitions::consistent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<Quota, int, QuotaLess> per_robot;
  std::map<Participant, int> matched_of, candidates_of;
  std::size_t entries = 0, pending_entries = 0, queued = 0, candidate_entries = 0;
  for (const auto& [writer, m] : writers_) {
    if (candidates_.count(writer) != 0 || m.robots.empty()) return false;
    if (!std::is_sorted(m.robots.begin(), m.robots.end()) ||
        !std::is_sorted(m.pending.begin(), m.pending.end())) {
      return false;
    }
    for (const std::string& r : m.robots) {
      if (std::binary_search(m.pending.begin(), m.pending.end(), r)) return false;
      ++per_robot[Quota{m.topic, r}];
    }
    for (const std::string& r : m.pending) {
      const auto queue = pending_.find(QuotaRef{m.topic, r});
      if (queue == pending_.end()) return false;
      const auto own = queue->second.find(m.order);
      if (own == queue->second.end() || own->second != writer) return false;
    }
    entries += m.robots.size();
    pending_entries += m.pending.size();
    ++matched_of[participant_of(writer)];
  }
  for (const auto& [robot, queue] : pending_) {
    if (queue.empty()) return false;
    queued += queue.size();
  }
  for (const auto& [writer, c] : candidates_) {
    const auto& in = c.matches > 0 ? waiting_ : by_age_;
    const auto at = in.find(c.order);
    if (at == in.end() || at->second != writer || c.robots.empty()) return false;
    candidate_entries += c.robots.size();
    ++candidates_of[participant_of(writer)];
  }
  for (const auto& [robot, count] : per_robot) {
    if (count > kMaxPerRobot) return false;
  }
  return per_robot == per_robot_ && matched_of == matched_of_ && candidates_of == candidates_of_ &&
         entries == entries_ && pending_entries == pending_entries_ && queued == pending_entries_ &&
         candidate_entries == candidate_entries_ &&
         by_age_.size() + waiting_.size() == candidates_.size() && writers_.size() <= capacity_ &&
         pending_entries_ <= kMaxPendingEntries;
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

std::uint64_t WriterPartitions::topic_moves() const { return topic_moves_.load(); }

const char* WriterPartitions::refusal_note() const {
  const bool refused = refused_.load() != 0, moved = topic_moves_.load() != 0;
  if (refused && moved) {
    return "; or it was refused by the bounds of the table of writers, or forgotten for an "
           "announcement on another topic (writer_partitions.hpp)";
  }
  if (refused)
    return "; or it was refused by the bounds of the table of writers (writer_partitions.hpp)";
  if (moved)
    return "; or it was forgotten for an announcement on another topic (writer_partitions.hpp)";
  return "";
}

}  // namespace hk::common
