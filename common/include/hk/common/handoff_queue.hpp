// SPDX-License-Identifier: Apache-2.0
#pragma once
// A bounded first-in first-out queue of preallocated slots, for handing records from the
// real-time thread to a thread that may block (publish, write files, log), or back.
//
// The producer fills the next free slot in place (push takes a function that writes into the
// slot), so a record whose buffers fit the slot's is handed over without allocation; the consumer
// copies the oldest slot out. Slots are made once, from a prototype, and can be re-shaped while
// the queue is empty (reshape: e.g. matrices sized when the controller starts).
//
// kNever: push only when the lock is free at once and there is room, else the record is dropped
//         and counted (the real-time thread never waits);
// kForRoom: push waits for the lock and for room (lockstep runs, where nothing may be lost).
// Thread-safe for any number of producers and consumers; the critical sections copy one record.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

namespace hk::common {

enum class HandoffWait { kNever, kForRoom };

template <typename T>
class HandoffQueue {
 public:
  explicit HandoffQueue(std::size_t capacity, const T& prototype = T{})
      : slots_(capacity == 0 ? 1 : capacity, prototype) {}
  HandoffQueue(const HandoffQueue&) = delete;
  HandoffQueue& operator=(const HandoffQueue&) = delete;

  // Writes one record through fill(T& slot). Returns false when it was dropped (kNever only).
  template <typename Fill>
  bool push(Fill&& fill, HandoffWait wait) {
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    if (wait == HandoffWait::kNever) {
      if (!lock.try_lock() || count_ == slots_.size()) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    } else {
      lock.lock();
      room_.wait(lock, [this] { return count_ < slots_.size() || closed_; });
      if (closed_ && count_ == slots_.size()) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    fill(slots_[(head_ + count_) % slots_.size()]);
    ++count_;
    return true;
  }

  // Copies the oldest record into `out` and frees its slot. False when the queue is empty.
  bool pop(T& out) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (count_ == 0) return false;
      out = slots_[head_];
      head_ = (head_ + 1) % slots_.size();
      --count_;
    }
    room_.notify_one();
    return true;
  }

  // Applies shape(T&) to every slot; waits until the queue is empty first (or closed).
  template <typename Shape>
  void reshape(Shape&& shape) {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [this] { return count_ == 0 || closed_; });
    for (auto& s : slots_) shape(s);
  }

  // Producers waiting for room give up (their records are dropped): the consumer is leaving.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    room_.notify_all();
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  std::size_t capacity() const { return slots_.size(); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  mutable std::mutex mutex_;
  std::condition_variable room_;
  std::vector<T> slots_;
  std::size_t head_ = 0, count_ = 0;
  bool closed_ = false;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hk::common
