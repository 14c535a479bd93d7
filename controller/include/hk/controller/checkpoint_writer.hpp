// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes checkpoints on a thread of its own, so that the control loop neither waits for the disk
// nor allocates: submit() copies the controller into a snapshot of the same size (Eigen copies
// between equal shapes do not allocate) under a try-lock, and returns at once; the thread turns
// the snapshot into JSON and writes it atomically. When the thread is busy with the previous
// snapshot, submit() skips (returns false). flush() waits until the last snapshot is on disk.

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "hk/common/atomic_file.hpp"
#include "hk/common/library_log.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::controller {

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string path)
      : path_(std::move(path)), thread_([this] { run(); }) {}
  ~CheckpointWriter() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  // Sizes the snapshot for `controller` (at start-up, so that submit() allocates nothing).
  void reserve(const HomeokineticController& controller) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!snapshot_) snapshot_.emplace(controller);
  }

  // Real-time safe once the snapshot exists (reserve(); else the first call allocates it).
  bool submit(const HomeokineticController& controller) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock() || pending_ || writing_) return false;
    if (snapshot_) {
      *snapshot_ = controller;
    } else {
      snapshot_.emplace(controller);
    }
    pending_ = true;
    lock.unlock();
    wake_.notify_one();
    return true;
  }

  // Blocks until every submitted snapshot is written, then writes `controller` and waits again.
  void write_now(const HomeokineticController& controller) {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return !pending_ && !writing_; });
    lock.unlock();
    while (!submit(controller)) {
    }
    lock.lock();
    idle_.wait(lock, [this] { return !pending_ && !writing_; });
  }

  // Snapshots that could not be written (each logged); read from any thread.
  std::size_t failures() const { return failures_.load(); }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return pending_ || stop_; });
      if (!pending_ && stop_) return;
      pending_ = false;
      writing_ = true;
      lock.unlock();
      try {
        common::write_file_atomically(path_, checkpoint_json(*snapshot_).dump(1) + "\n");
      } catch (const std::exception& e) {
        ++failures_;
        common::library_log(common::LogLevel::kError, "hk-controller: checkpoint not written: %s",
                            e.what());
      }
      lock.lock();
      writing_ = false;
      idle_.notify_all();
    }
  }

  std::string path_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::optional<HomeokineticController> snapshot_;  // read by the thread only while writing_
  bool pending_ = false;
  bool writing_ = false;
  bool stop_ = false;
  std::atomic<std::size_t> failures_{0};
  std::thread thread_;
};

}  // namespace hk::controller
