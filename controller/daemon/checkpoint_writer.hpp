#pragma once
// Writes checkpoints on a thread of its own, so that the control loop never waits for the disk:
// submit() hands over the text without blocking (when a write is still in progress, the newer
// text replaces the queued one), the thread writes it atomically. flush() waits for the queue.

#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "hk/common/atomic_file.hpp"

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

  // Never blocks on I/O; returns false when the writer was busy taking the lock (then skipped).
  bool submit(std::string text) {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return false;
    queued_ = std::move(text);
    has_queued_ = true;
    lock.unlock();
    wake_.notify_one();
    return true;
  }

  // Blocks until the queued text is on disk.
  void flush() {
    std::unique_lock<std::mutex> lock(mutex_);
    idle_.wait(lock, [this] { return !has_queued_ && !writing_; });
  }

  std::size_t failures() const { return failures_; }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return has_queued_ || stop_; });
      if (!has_queued_ && stop_) return;
      std::string text = std::move(queued_);
      has_queued_ = false;
      writing_ = true;
      lock.unlock();
      try {
        common::write_file_atomically(path_, text);
      } catch (const std::exception& e) {
        ++failures_;
        std::fprintf(stderr, "hk-controller: checkpoint not written: %s\n", e.what());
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
  std::string queued_;
  bool has_queued_ = false;
  bool writing_ = false;
  bool stop_ = false;
  std::size_t failures_ = 0;
  std::thread thread_;
};

}  // namespace hk::controller
