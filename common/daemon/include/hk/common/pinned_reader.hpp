// SPDX-License-Identifier: Apache-2.0
#pragma once
// The reader of a daemon's own robot's loop topic (the controller's hk/sensors, the plant's
// hk/motors), built so that nothing else on the domain can displace or drive it:
//   - it reads in the robot's partition (topic_names.hpp), so other robots' writers never match;
//   - a listener drains every sample as it arrives (Fast DDS's receive thread), so a flood, under
//     this robot's name or another's, cannot push good samples out of a keep-last history; samples
//     keyed for another robot are dropped there, counted and logged (rate-limited): in this
//     robot's partition they come from a misconfigured or hostile writer. (A DDS content
//     filter on the key would drop them before the history, but Fast DDS 2.9's SQL filter needs
//     the types' TypeObject, which fastddsgen -typeobject makes and Cyclone DDS rejects.)
//   - each sample of this robot must carry WIRE_VERSION_CURRENT (bounds.idl) and pass `check`
//     (the daemon's validity rule); then it is offered to a WriterPin (writer_pin.hpp): only valid
//     samples from the pinned writer are admitted, into a ring of kCapacity (the oldest is
//     overwritten, counted);
//   - invalid and foreign samples are counted and logged through a RateLimitedLog, foreign ones
//     with the writer's GUID; the pin is released when its writer unmatches or loses liveliness.
// The daemon's loop takes admitted samples with take_next() (lockstep: each in order) or
// take_newest() (realtime); data_condition() is triggered while an admitted sample waits, for
// the loop's DaemonWaitSet (no polling).
// take_next(), take_newest() and counters() lock one mutex briefly and do not allocate once the
// ring's samples have grown to their size.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "bounds.h"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_name.hpp"
#include "hk/common/writer_pin.hpp"

namespace hk::common {

struct PinnedReaderCounters {
  std::uint64_t admitted = 0;            // valid samples of the pinned writer
  std::uint64_t invalid = 0;             // refused: another wire version or by the check
  std::uint64_t other_wire_version = 0;  // of those, refused for their wire_version
  std::uint64_t foreign = 0;             // valid, from another writer while the pin held
  std::uint64_t overwritten = 0;         // admitted but never taken (the ring was full)
  std::uint64_t other_robots = 0;        // samples of other robots (dropped)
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
class PinnedReader : private fdds::DataReaderListener {
 public:
  static constexpr int kCapacity = 16;
  // Fills `reason` and returns false when a sample is not valid.
  using Check = std::function<bool(const T&, char* reason, std::size_t size)>;

  // `what` names the samples in logs ("sensor frame"); `robot` must be a robot name.
  PinnedReader(DdsParticipant& participant, const std::string& topic, const std::string& robot,
               const fdds::DataReaderQos& qos, Check check, RateLimitedLog& log, const char* what,
               std::int64_t release_after_ns)
      : subscriber_(participant.subscriber(robot)),
        robot_(robot),
        check_(std::move(check)),
        log_(log),
        pin_(release_after_ns) {
    if (!is_robot_name(robot)) throw std::invalid_argument("not a robot name: " + robot);
    std::snprintf(rejected_kind_, sizeof rejected_kind_, "rejected %s", what);
    std::snprintf(foreign_kind_, sizeof foreign_kind_, "ignored %s of another writer", what);
    std::snprintf(pinned_kind_, sizeof pinned_kind_, "following the writer of %ss", what);
    std::snprintf(other_robot_kind_, sizeof other_robot_kind_, "%s of another robot", what);
    reader_ = subscriber_->create_datareader(participant.topic<PubSubType>(topic), qos, this,
                                             fdds::StatusMask::data_available()
                                                 << fdds::StatusMask::subscription_matched()
                                                 << fdds::StatusMask::liveliness_changed());
    if (reader_ == nullptr) throw participant.refused("reader", topic, robot);
  }
  ~PinnedReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  PinnedReader(const PinnedReader&) = delete;
  PinnedReader& operator=(const PinnedReader&) = delete;

  // The oldest admitted sample not taken yet.
  bool take_next(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_ == 0) return false;
    out = ring_[head_];
    head_ = (head_ + 1) % kCapacity;
    if (--count_ == 0) guard_.set_trigger_value(false);
    return true;
  }
  // The newest admitted sample; older ones not taken are dropped.
  bool take_newest(T& out) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (count_ == 0) return false;
    out = ring_[(head_ + count_ - 1) % kCapacity];
    head_ = count_ = 0;
    guard_.set_trigger_value(false);
    return true;
  }
  // Triggered while an admitted sample waits to be taken: for a DaemonWaitSet.
  fdds::Condition& data_condition() { return guard_; }
  // Forget the pinned writer: the next valid sample from any writer is followed.
  void release_pin() {
    std::lock_guard<std::mutex> lock(mutex_);
    pin_.release();
  }
  PinnedReaderCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    PinnedReaderCounters c = counters_;
    c.pin_releases = pin_.releases();
    c.other_robots = other_robots_.load(std::memory_order_relaxed);
    c.other_writers = pin_.foreign_writers();
    c.matched_writers = matched_writers_;
    c.pinned = pin_.pinned();
    c.writer = pin_.writer();
    return c;
  }

 private:
  static WriterGuid guid_of(const fdds::InstanceHandle_t& handle) {
    WriterGuid g{};
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = handle.value[i];
    return g;
  }

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&scratch_, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (scratch_.robot() != robot_) {
        // In this robot's partition, another robot's name: a misconfigured or hostile writer.
        other_robots_.fetch_add(1, std::memory_order_relaxed);
        char who[kGuidTextSize];
        format_guid(guid_of(info.publication_handle), who);
        log_.event(monotonic_ns(), other_robot_kind_, "keyed '%s', not %s (writer %s)",
                   log_excerpt(scratch_.robot().to_string()).c_str(), robot_.c_str(), who);
        continue;
      }
      admit(guid_of(info.publication_handle));
    }
  }

  void admit(const WriterGuid& writer) {
    const std::int64_t now = monotonic_ns();
    char reason[sizeof(PinnedReaderCounters::last_invalid)];
    char who[kGuidTextSize], whom[kGuidTextSize];
    const bool other_version = scratch_.wire_version() != hk::WIRE_VERSION_CURRENT;
    if (other_version) {
      std::snprintf(reason, sizeof reason, "wire_version %u, this daemon speaks %u",
                    static_cast<unsigned>(scratch_.wire_version()),
                    static_cast<unsigned>(hk::WIRE_VERSION_CURRENT));
    }
    if (other_version || !check_(scratch_, reason, sizeof reason)) {
      format_guid(writer, who);
      std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.invalid;
      if (other_version) ++counters_.other_wire_version;
      std::snprintf(counters_.last_invalid, sizeof counters_.last_invalid, "%s", reason);
      counters_.last_invalid_ns = now;
      log_.event(now, rejected_kind_, "%s (writer %s)", reason, who);
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    switch (pin_.offer(writer, now)) {
      case WriterPin::Verdict::kForeign:
        ++counters_.foreign;
        format_guid(writer, who);
        format_guid(pin_.writer(), whom);
        log_.event(now, foreign_kind_, "writer %s (following %s): a duplicate or a spoofer", who,
                   whom);
        return;
      case WriterPin::Verdict::kPinnedNow:
        format_guid(writer, who);
        log_.event(now, pinned_kind_, "writer %s", who);
        break;
      case WriterPin::Verdict::kPinned:
        break;
    }
    ++counters_.admitted;
    if (count_ == kCapacity) {
      head_ = (head_ + 1) % kCapacity;
      --count_;
      ++counters_.overwritten;
    }
    ring_[(head_ + count_) % kCapacity] = scratch_;
    ++count_;
    guard_.set_trigger_value(true);
  }

  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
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
    std::lock_guard<std::mutex> lock(mutex_);
    pin_.writer_gone(guid_of(handle));
  }

  fdds::Subscriber* subscriber_;
  std::string robot_;
  Check check_;
  RateLimitedLog& log_;
  std::atomic<std::uint64_t> other_robots_{0};
  fdds::DataReader* reader_ = nullptr;
  fdds::GuardCondition guard_;
  mutable std::mutex mutex_;
  WriterPin pin_;
  int matched_writers_ = 0;
  PinnedReaderCounters counters_;
  T scratch_;  // the listener's (only its thread touches it)
  std::array<T, kCapacity> ring_;
  int head_ = 0, count_ = 0;
  char rejected_kind_[64], foreign_kind_[64], pinned_kind_[64], other_robot_kind_[64];
};

}  // namespace hk::common
