// SPDX-License-Identifier: Apache-2.0
#pragma once
// SIGINT/SIGTERM handling shared by the daemons: the first signal asks for a clean shutdown
// (shutdown_requested() turns true; loops finish their step, write what they must and exit); a
// second one at least 2 s later ends the process at once (repeats within 2 s, such as timeout(1)
// signalling both the child and its group, count as the same request).
//
// Waiting threads are woken, not left to poll: the handler writes to a pipe (async-signal-safe),
// and a watcher thread then runs every callback added with add_shutdown_callback() (a daemon's
// wait set triggers its guard condition there, daemon_wait_set.hpp).

#include <functional>

namespace hk::common {

void install_shutdown_handlers();
bool shutdown_requested();
// The signal that asked for the shutdown, 0 when none.
int shutdown_signal();

// Runs `callback` on the watcher thread when the shutdown is requested (at once if it already
// was). Returns an id for remove_shutdown_callback(). At most 64 at a time (throws beyond).
int add_shutdown_callback(std::function<void()> callback);
void remove_shutdown_callback(int id);

}  // namespace hk::common
