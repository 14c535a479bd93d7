// SPDX-License-Identifier: Apache-2.0
#pragma once
// The reader of a daemon's own robots' loop topic (the controller's hk/sensors, the plant's
// hk/motors), for one robot or a fleet (robot_roster.hpp), built so that nothing else on the
// domain can displace or drive it:
//   - it reads in its robots' partitions (topic_names.hpp), so writers of other robots never
//     match; in a fleet, a sample keyed for robot R is admitted only from a matched writer that
//     discovery saw in R's partition (writer_partitions.hpp; this reader's matches charge it),
//     so the plant of robot A, matched through A's partition, cannot speak for robot B of the
//     same fleet;
//   - a listener drains every sample as it arrives (Fast DDS's receive thread), so a flood, under
//     one of these robots' names or another's, cannot push good samples out of a keep-last
//     history; samples keyed for a robot outside the roster are dropped there: from the writer
//     pinned for one of this reader's robots they are a fleet's other robots ("siblings":
//     a fleet plant writes in every one of its robots' partitions, so a controller of one of
//     them hears all), counted only; from any other writer they are counted and logged
//     (rate-limited), with the writer's GUID;
//   - each sample must carry WIRE_VERSION_CURRENT (bounds.idl) and pass `check` (the daemon's
//     validity rule); then it is offered to its robot's WriterPin (writer_pin.hpp): only valid
//     samples from the pinned writer are admitted, into the robot's ring of kCapacity (the oldest
//     is overwritten, counted); one robot's flood or faults never touch another robot's ring;
//   - the pins are released when their writer unmatches or loses liveliness.
// The daemon's loop takes admitted samples with take_next(robot) (lockstep: each in order) or
// take_newest(robot) (realtime); data_condition() is triggered while an admitted sample of any
// robot waits, for the loop's DaemonWaitSet (no polling).
// take_next(), take_newest() and counters() lock one mutex briefly and do not allocate once the
// rings' samples have grown to their size; the listener logs only after releasing it. In a
// fleet, `log` should keep its robots' bursts apart (RateLimitedLog::Settings::subjects = the
// roster's size): a flood for one robot then never hides another's first rejections. Matched
// writers are counted per reader: for a fleet, counters(robot).matched_writers is the writers that
// sent the robot valid samples and are not known to be gone (a silent second writer of one robot is
// seen only with a fleet of one).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "bounds.h"
#include "hk/common/daemon_log.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/robot_roster.hpp"
#include "hk/common/writer_pin.hpp"

namespace hk::common {

struct PinnedReaderCounters {
  std::uint64_t admitted = 0;            // valid samples of the pinned writer
  std::uint64_t invalid = 0;             // refused: another wire version or by the check
  std::uint64_t other_wire_version = 0;  // of those, refused for their wire_version
  std::uint64_t foreign = 0;             // valid, from another writer while the pin held
  std::uint64_t overwritten = 0;         // admitted but never taken (the ring was full)
  // Reader-wide: samples of robots outside the roster (dropped), and of those the ones from a
  // pinned writer (a fleet's other robots, not logged); samples of a robot of the roster from
  // a writer not seen in its partition (fleets only).
  std::uint64_t other_robots = 0;
  std::uint64_t siblings = 0;
  std::uint64_t not_granted = 0;
  // Reader-wide: every instance Fast DDS gives the reader is spent (topic_qos.hpp), and this
  // robot has not been heard from: none of its samples can arrive until the daemon restarts.
  bool instances_spent = false;
  bool heard = false;  // a sample of this robot has reached the reader
  std::uint64_t pin_releases = 0;
  int other_writers = 0;  // other writers of this robot seen while pinned (duplicates)
  // Writers matched now (authorised: with the secure profile Fast DDS has checked their
  // permissions); more than one is a second plant (or controller), silent or not.
  int matched_writers = 0;
  bool pinned = false;
  WriterGuid writer{};
  char last_invalid[160] = {};  // the reason of the newest refused sample
  std::int64_t last_invalid_ns = 0;
};

template <typename T, typename PubSubType>
class FleetReader : private fdds::DataReaderListener {
 public:
  static constexpr int kCapacity = 16;
  // Fills `reason` and returns false when a sample of robot `robot` (an index of the roster) is
  // not valid.
  using Check = std::function<bool(int robot, const T&, char* reason, std::size_t size)>;

  // `what` names the samples in logs ("sensor frame").
  FleetReader(DdsParticipant& participant, const std::string& topic, RobotRoster roster,
              const fdds::DataReaderQos& qos, Check check, RateLimitedLog& log, const char* what,
              std::int64_t release_after_ns)
      : roster_(std::move(roster)),
        participant_(participant),
        subscriber_(participant.subscriber(roster_.partitions())),
        check_(std::move(check)),
        log_(log),
        max_instances_(qos.resource_limits().max_instances) {
    if (roster_.size() < 1) throw std::invalid_argument("a reader of no robots");
    slots_.reserve(static_cast<std::size_t>(roster_.size()));
    for (int i = 0; i < roster_.size(); ++i) {
      slots_.emplace_back(new Slot(release_after_ns));
      if (roster_.size() > 1) {
        std::snprintf(slots_.back()->label, sizeof slots_.back()->label,
                      "%s: ", roster_.name(i).c_str());
      }
    }
    std::snprintf(rejected_kind_, sizeof rejected_kind_, "rejected %s", what);
    std::snprintf(foreign_kind_, sizeof foreign_kind_, "ignored %s of another writer", what);
    std::snprintf(pinned_kind_, sizeof pinned_kind_, "following the writer of %ss", what);
    std::snprintf(other_robot_kind_, sizeof other_robot_kind_, "%s of another robot", what);
    std::snprintf(not_granted_kind_, sizeof not_granted_kind_, "%s from a writer of another robot",
                  what);
    reader_ = subscriber_->create_datareader(participant.topic<PubSubType>(topic), qos, this,
                                             fdds::StatusMask::data_available()
                                                 << fdds::StatusMask::subscription_matched()
                                                 << fdds::StatusMask::liveliness_changed());
    if (reader_ == nullptr) throw participant.refused("reader", topic, roster_.partitions());
  }
  ~FleetReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  FleetReader(const FleetReader&) = delete;
  FleetReader& operator=(const FleetReader&) = delete;

  const RobotRoster& roster() const { return roster_; }

  // The oldest admitted sample of `robot` (an index of the roster) not taken yet.
  bool take_next(int robot, T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    Slot& s = *slots_[static_cast<std::size_t>(robot)];
    if (s.count == 0) return false;
    out = s.ring[static_cast<std::size_t>(s.head)];
    s.head = (s.head + 1) % kCapacity;
    --s.count;
    taken(1);
    return true;
  }
  // The newest admitted sample of `robot`; its older ones not taken are dropped. `arrived_ns`
  // (if given) gets the CLOCK_MONOTONIC time it was admitted.
  bool take_newest(int robot, T& out, std::int64_t* arrived_ns = nullptr) {
    std::lock_guard<std::mutex> lock(mutex_);
    Slot& s = *slots_[static_cast<std::size_t>(robot)];
    if (s.count == 0) return false;
    out = s.ring[static_cast<std::size_t>((s.head + s.count - 1) % kCapacity)];
    if (arrived_ns != nullptr) *arrived_ns = s.newest_ns;
    taken(s.count);
    s.head = s.count = 0;
    return true;
  }
  // Triggered while an admitted sample of any robot waits to be taken: for a DaemonWaitSet.
  fdds::Condition& data_condition() { return guard_; }
  // Forget `robot`'s pinned writer: the next valid sample from any writer is followed.
  void release_pin(int robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[static_cast<std::size_t>(robot)]->pin.release();
  }
  PinnedReaderCounters counters(int robot) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const Slot& s = *slots_[static_cast<std::size_t>(robot)];
    PinnedReaderCounters c = s.counters;
    c.pin_releases = s.pin.releases();
    c.other_robots = other_robots_.load(std::memory_order_relaxed);
    c.siblings = siblings_.load(std::memory_order_relaxed);
    c.not_granted = not_granted_.load(std::memory_order_relaxed);
    c.heard = s.heard;
    c.instances_spent = !s.heard && instances_spent_.load(std::memory_order_relaxed);
    c.other_writers = s.pin.foreign_writers();
    c.matched_writers =
        roster_.size() == 1 ? matched_writers_ : (s.pin.pinned() ? 1 : 0) + c.other_writers;
    c.pinned = s.pin.pinned();
    c.writer = s.pin.writer();
    return c;
  }

 private:
  struct Slot {
    explicit Slot(std::int64_t release_after_ns) : pin(release_after_ns) {}
    WriterPin pin;
    bool heard = false;
    char label[kRobotNameMax + 3] = {};  // "name: " in a fleet's log lines, "" for one robot
    PinnedReaderCounters counters;
    std::array<T, kCapacity> ring;
    int head = 0, count = 0;
    std::int64_t newest_ns = 0;  // when the newest sample of the ring was admitted
  };

  static WriterGuid guid_of(const fdds::InstanceHandle_t& handle) {
    WriterGuid g{};
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = handle.value[i];
    return g;
  }
  // With the lock held.
  void taken(int n) {
    waiting_ -= n;
    if (waiting_ == 0) guard_.set_trigger_value(false);
  }
  bool pinned_for_any(const WriterGuid& writer) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : slots_) {
      if (s->pin.pinned() && s->pin.writer() == writer) return true;
    }
    return false;
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&scratch_, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      // Every sample, data or not, holds the instance its key hash names (the sender's hash,
      // not necessarily the payload's name): that is what uses the reader's instances up.
      note_instance(info.instance_handle);
      if (!info.valid_data) continue;
      const WriterGuid writer = guid_of(info.publication_handle);
      const std::string_view key(scratch_.robot().c_str(), scratch_.robot().size());
      const int robot = roster_.index_of(key);
      if (robot >= 0) heard(robot);
      if (robot < 0) {
        // A sibling: the writer followed for one of these robots, in the partition of the
        // robot it names (a fleet writer's other robots). Anything else is logged.
        if (pinned_for_any(writer) && participant_.writer_partitions().admits(writer, key)) {
          siblings_.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        // In these robots' partitions, another robot's name: a misconfigured or hostile writer.
        other_robots_.fetch_add(1, std::memory_order_relaxed);
        char who[kGuidTextSize];
        format_guid(writer, who);
        log_.event(monotonic_ns(), other_robot_kind_, "keyed '%s', not one of %s (writer %s)",
                   log_excerpt(key).c_str(), roster_excerpt(), who);
        continue;
      }
      if (roster_.size() > 1 && !participant_.writer_partitions().admits(writer, key)) {
        not_granted_.fetch_add(1, std::memory_order_relaxed);
        char who[kGuidTextSize];
        format_guid(writer, who);
        // One burst for the reader: the key is the sender's to choose, so a burst per named
        // robot would let one writer multiply the lines by the fleet's size.
        log_.event(monotonic_ns(), not_granted_kind_,
                   "keyed '%s' from writer %s, which does not publish in its partition%s",
                   log_excerpt(key).c_str(), who, participant_.writer_partitions().refusal_note());
        continue;
      }
      admit(robot, writer);
    }
  }

  void heard(int robot) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_[static_cast<std::size_t>(robot)]->heard = true;
  }

  // Each instance that reaches the reader is taken for good (Fast DDS 2.9.1: topic_qos.hpp).
  // When they are all taken and a robot of the roster has not been heard from, say so, once.
  void note_instance(const fdds::InstanceHandle_t& handle) {
    WriterGuid instance{};
    for (std::size_t i = 0; i < instance.size(); ++i) instance[i] = handle.value[i];
    int unheard = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (static_cast<int>(instances_.size()) >= max_instances_ ||
          !instances_.insert(instance).second ||
          static_cast<int>(instances_.size()) < max_instances_) {
        return;
      }
      instances_spent_ = true;
      for (const auto& s : slots_) unheard += s->heard ? 0 : 1;
    }
    if (unheard == 0) return;
    hk::common::log_printf(
        LogLevel::kError,
        "%s: every DDS instance of the reader is taken (%d): %d of its robots, not heard from "
        "yet, cannot be received until the daemon restarts (Fast DDS 2.9.1 never frees a "
        "reader's instance; keys of other robots, or invented ones, took them)",
        roster_excerpt(), max_instances_, unheard);
  }

  const char* roster_excerpt() const {
    return roster_.size() == 1 ? roster_.name(0).c_str() : "the fleet";
  }

  // Logs go out after the lock is released (the loop's take_next() never waits for a line to
  // be formatted), each robot's under its own burst (RateLimitedLog::event_of).
  void admit(int robot, const WriterGuid& writer) {
    Slot& slot = *slots_[static_cast<std::size_t>(robot)];
    const std::int64_t now = monotonic_ns();
    char reason[sizeof(PinnedReaderCounters::last_invalid)];
    char who[kGuidTextSize], whom[kGuidTextSize];
    const bool other_version = scratch_.wire_version() != hk::WIRE_VERSION_CURRENT;
    if (other_version) {
      std::snprintf(reason, sizeof reason, "wire_version %u, this daemon speaks %u",
                    static_cast<unsigned>(scratch_.wire_version()),
                    static_cast<unsigned>(hk::WIRE_VERSION_CURRENT));
    }
    if (other_version || !check_(robot, scratch_, reason, sizeof reason)) {
      format_guid(writer, who);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++slot.counters.invalid;
        if (other_version) ++slot.counters.other_wire_version;
        std::snprintf(slot.counters.last_invalid, sizeof slot.counters.last_invalid, "%s", reason);
        slot.counters.last_invalid_ns = now;
      }
      log_.event_of(now, robot, rejected_kind_, "%s%s (writer %s)", slot.label, reason, who);
      return;
    }
    WriterPin::Verdict verdict;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      verdict = slot.pin.offer(writer, now);
      if (verdict == WriterPin::Verdict::kForeign) {
        ++slot.counters.foreign;
        format_guid(slot.pin.writer(), whom);
      } else {
        ++slot.counters.admitted;
        if (slot.count == kCapacity) {
          slot.head = (slot.head + 1) % kCapacity;
          --slot.count;
          --waiting_;
          ++slot.counters.overwritten;
        }
        slot.ring[static_cast<std::size_t>((slot.head + slot.count) % kCapacity)] = scratch_;
        slot.newest_ns = now;
        ++slot.count;
        ++waiting_;
        guard_.set_trigger_value(true);
      }
    }
    if (verdict != WriterPin::Verdict::kPinned) format_guid(writer, who);
    if (verdict == WriterPin::Verdict::kForeign) {
      log_.event_of(now, robot, foreign_kind_,
                    "%s: writer %s (following %s): a duplicate or a spoofer",
                    scratch_.robot().c_str(), who, whom);
    } else if (verdict == WriterPin::Verdict::kPinnedNow) {
      log_.event_of(now, robot, pinned_kind_, "%swriter %s", slot.label, who);
    }
  }

  void on_subscription_matched(fdds::DataReader* reader,
                               const fdds::SubscriptionMatchedStatus& status) override {
    participant_.reader_matched(reader, status);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      matched_writers_ = status.current_count;
    }
    if (status.current_count_change < 0) gone(status.last_publication_handle);
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0) gone(status.last_publication_handle);
  }
  void gone(const fdds::InstanceHandle_t& handle) {
    const WriterGuid writer = guid_of(handle);
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& s : slots_) s->pin.writer_gone(writer);
  }

  const RobotRoster roster_;
  DdsParticipant& participant_;
  fdds::Subscriber* subscriber_;
  Check check_;
  RateLimitedLog& log_;
  std::atomic<std::uint64_t> other_robots_{0}, siblings_{0}, not_granted_{0};
  fdds::DataReader* reader_ = nullptr;
  fdds::GuardCondition guard_;
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<Slot>> slots_;
  int matched_writers_ = 0;
  int waiting_ = 0;  // admitted samples not taken, over all robots
  const int max_instances_;
  std::set<WriterGuid> instances_;  // key hashes seen (16 bytes each): at most max_instances_
  std::atomic<bool> instances_spent_{false};
  T scratch_;  // the listener's (only its thread touches it)
  char rejected_kind_[64], foreign_kind_[64], pinned_kind_[64], other_robot_kind_[64],
      not_granted_kind_[80];
};

}  // namespace hk::common
