// SPDX-License-Identifier: Apache-2.0
#pragma once
// Writes checkpoints on a thread of its own, so that the control loop neither waits for the disk
// nor allocates: submit() copies the controller into a snapshot of the same size (Eigen copies
// between equal shapes do not allocate) under a try-lock, and returns at once; the thread turns
// the snapshot into JSON and writes it atomically. When the thread is busy with the previous
// snapshot of that robot, submit() skips (returns false). One thread serves every robot of a
// fleet: each robot's file is a slot (add(), at start-up), taken in turn when several are due.
// write_now() waits until the last snapshot is on disk.
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hk/common/atomic_file.hpp"
#include "hk/common/library_log.hpp"
#include "hk/controller/checkpoint.hpp"
#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::controller {

class CheckpointWriter {
 public:
  CheckpointWriter() : thread_([this] { run(); }) {}
  // One robot's checkpoints: its file is slot 0.
  explicit CheckpointWriter(std::string path) : CheckpointWriter() { add(std::move(path)); }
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

  // A robot's checkpoint file, at start-up (allocates): its slot, 0, 1, ...
  int add(std::string path) {
    std::lock_guard<std::mutex> lock(mutex_);
    slots_.push_back(std::make_unique<Slot>());
    slots_.back()->path = std::move(path);
    return static_cast<int>(slots_.size()) - 1;
  }

  // Sizes the slot's snapshot for `controller` (at start-up, so that submit() allocates nothing).
  void reserve(const HomeokineticController& controller, int slot = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    Slot& s = *slots_.at(static_cast<std::size_t>(slot));
    if (!s.snapshot) s.snapshot.emplace(controller);
  }

  // Real-time safe once the slot's snapshot exists (reserve(); else the first call allocates it).
  // Precondition: `slot` came from add().
  bool submit(const HomeokineticController& controller, int slot = 0) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    Slot& s = *slots_[static_cast<std::size_t>(slot)];
    if (s.pending || s.writing) return false;
    stage(s, controller);
    lock.unlock();
    wake_.notify_one();
    return true;
  }

  // Blocks until the slot's submitted snapshots are written, then writes `controller` and waits
  // again.
  void write_now(const HomeokineticController& controller, int slot = 0) {
    std::unique_lock<std::mutex> lock(mutex_);
    Slot& s = *slots_.at(static_cast<std::size_t>(slot));
    idle_.wait(lock, [&s] { return !s.pending && !s.writing; });
    stage(s, controller);
    wake_.notify_one();
    idle_.wait(lock, [&s] { return !s.pending && !s.writing; });
  }

  // The slot's snapshots that could not be written (each logged); read from any thread.
  std::size_t failures(int slot = 0) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return slots_.at(static_cast<std::size_t>(slot))->failures;
  }

 private:
  struct Slot {
    std::string path;
    std::optional<HomeokineticController> snapshot;  // read by the thread only while writing
    bool pending = false;
    bool writing = false;
    std::size_t failures = 0;
  };

  // With the lock held: the slot's snapshot (allocated once) becomes `controller`, due.
  static void stage(Slot& s, const HomeokineticController& controller) {
    if (s.snapshot) {
      *s.snapshot = controller;
    } else {
      s.snapshot.emplace(controller);
    }
    s.pending = true;
  }

  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    std::size_t next = 0;  // where the search for a due slot starts: each in turn
    while (true) {
      Slot* due = nullptr;
      wake_.wait(lock, [&] {
        for (std::size_t k = 0; k < slots_.size() && due == nullptr; ++k) {
          Slot& s = *slots_[(next + k) % slots_.size()];
          if (s.pending) {
            due = &s;
            next = (next + k + 1) % slots_.size();
          }
        }
        return due != nullptr || stop_;
      });
      if (due == nullptr) return;  // stopped, nothing due
      due->pending = false;
      due->writing = true;
      lock.unlock();
      bool failed = false;
      try {
        common::write_file_atomically(due->path, checkpoint_json(*due->snapshot).dump(1) + "\n");
      } catch (const std::exception& e) {
        failed = true;
        common::library_log(common::LogLevel::kError,
                            "hk-controller: checkpoint %s not written: %s", due->path.c_str(),
                            e.what());
      }
      lock.lock();
      if (failed) ++due->failures;
      due->writing = false;
      idle_.notify_all();
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::vector<std::unique_ptr<Slot>> slots_;  // guarded by mutex_; added at start-up
  bool stop_ = false;
  std::thread thread_;  // last: starts once the rest exists
};

}  // namespace hk::controller
