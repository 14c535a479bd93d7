// SPDX-License-Identifier: Apache-2.0
#include "hk/common/shutdown_signal.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <ctime>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace hk::common {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_first_s = 0;
int g_pipe[2] = {-1, -1};

std::mutex g_mutex;
std::map<int, std::function<void()>> g_callbacks;
int g_next_id = 1;
bool g_fired = false;

std::sig_atomic_t monotonic_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<std::sig_atomic_t>(t.tv_sec);
}

void on_signal(int signal) {
  if (g_signal == 0) {
    g_signal = signal;
    g_first_s = monotonic_s();
    const char byte = 1;
    if (g_pipe[1] >= 0) {
      const ssize_t written = ::write(g_pipe[1], &byte, 1);
      (void)written;  // nothing to be done about a full pipe in a handler
    }
    return;
  }
  // A repeat within 2 s is the same request (e.g. timeout(1) signals the child and its group);
  // a later one means "stop now".
  if (monotonic_s() - g_first_s >= 2) _exit(128 + signal);
}

void watch() {
  char byte = 0;
  ssize_t n = 0;
  while ((n = ::read(g_pipe[0], &byte, 1)) < 0 && errno == EINTR) {
  }
  if (n != 1) return;  // the pipe failed: the waits still end at their deadlines
  std::lock_guard<std::mutex> lock(g_mutex);
  g_fired = true;
  for (auto& [id, callback] : g_callbacks) callback();
}

}  // namespace

void install_shutdown_handlers() {
  if (g_pipe[0] < 0) {
    if (::pipe2(g_pipe, O_CLOEXEC) != 0) throw std::runtime_error("cannot create a pipe");
    std::thread(watch).detach();
  }
  struct sigaction action {};
  action.sa_handler = &on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and loops check the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_signal != 0; }

int shutdown_signal() { return g_signal; }

int add_shutdown_callback(std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_callbacks.size() >= 64) throw std::length_error("more than 64 shutdown callbacks");
  if (g_fired) callback();
  const int id = g_next_id++;
  g_callbacks.emplace(id, std::move(callback));
  return id;
}

void remove_shutdown_callback(int id) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_callbacks.erase(id);
}

}  // namespace hk::common
