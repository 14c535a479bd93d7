// SPDX-License-Identifier: Apache-2.0
#include "hk/common/shutdown_signal.hpp"

#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <ctime>

namespace hk::common {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_first_s = 0;

std::sig_atomic_t monotonic_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);  // async-signal-safe
  return static_cast<std::sig_atomic_t>(t.tv_sec);
}

void on_signal(int signal) {
  if (g_signal == 0) {
    g_signal = signal;
    g_first_s = monotonic_s();
    return;
  }
  // A repeat within 2 s is the same request (e.g. timeout(1) signals the child and its group);
  // a later one means "stop now".
  if (monotonic_s() - g_first_s >= 2) _exit(128 + signal);
}

}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = &on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and loops check the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdown_requested() { return g_signal != 0; }

int shutdown_signal() { return g_signal; }

}  // namespace hk::common
