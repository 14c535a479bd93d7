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
// kNever: push only when the lock is free within a bounded number of tries and there is room,
//         else the record is dropped and counted (the real-time thread never sleeps);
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
  static constexpr int kLockAttempts = 256;  // kNever: tries of a busy lock before a drop
  explicit HandoffQueue(std::size_t capacity, const T& prototype = T{})
      : slots_(capacity == 0 ? 1 : capacity, prototype) {}
  HandoffQueue(const HandoffQueue&) = delete;
  HandoffQueue& operator=(const HandoffQueue&) = delete;

  // Writes one record through fill(T& slot). Returns false when it was dropped (kNever only).
  template <typename Fill>
  bool push(Fill&& fill, HandoffWait wait) {
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    if (wait == HandoffWait::kNever) {
      // The consumer holds the lock only while it copies one record out: a few more tries
      // (bounded, no sleep) find it free rather than drop a record for a busy lock.
      bool locked = lock.try_lock();
      for (int attempt = 0; !locked && attempt < kLockAttempts; ++attempt) locked = lock.try_lock();
      if (!locked || count_ == slots_.size()) {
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
    std::unique_lock<std::mutex> lock(mutex_);
    return take_locked(out, lock);
  }
  // The same for the real-time thread: false also when the lock stays busy for kLockAttempts
  // tries (the record waits for the next pass).
  bool try_pop(T& out) {
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    bool locked = lock.try_lock();
    for (int attempt = 0; !locked && attempt < kLockAttempts; ++attempt) locked = lock.try_lock();
    return locked && take_locked(out, lock);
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

  // Without the lock (the count of a moment): real-time safe.
  std::size_t size() const { return count_.load(std::memory_order_relaxed); }
  std::size_t capacity() const { return slots_.size(); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  bool take_locked(T& out, std::unique_lock<std::mutex>& lock) {
    if (count_ == 0) return false;
    out = slots_[head_];
    head_ = (head_ + 1) % slots_.size();
    --count_;
    lock.unlock();
    room_.notify_one();
    return true;
  }

  mutable std::mutex mutex_;
  std::condition_variable room_;
  std::vector<T> slots_;
  std::size_t head_ = 0;
  std::atomic<std::size_t> count_{0};  // changed under the lock, read without it by size()
  bool closed_ = false;
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace hk::common
