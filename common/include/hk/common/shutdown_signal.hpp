// SPDX-License-Identifier: Apache-2.0
#pragma once
// SIGINT/SIGTERM handling shared by the daemons: the first signal asks for a clean shutdown
// (shutdown_requested() turns true; loops finish their step, write what they must and exit); a
// second one at least 2 s later ends the process at once (repeats within 2 s, such as timeout(1)
// signalling both the child and its group, count as the same request). Waits in the daemons are
// bounded, so they notice.

namespace hk::common {

void install_shutdown_handlers();
bool shutdown_requested();
// The signal that asked for the shutdown, 0 when none.
int shutdown_signal();

}  // namespace hk::common
