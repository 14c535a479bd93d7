// SPDX-License-Identifier: Apache-2.0
#pragma once
// Whole-file writes that a crash cannot tear: the text goes to a temporary file in the same
// directory, is flushed to disk (fsync), and is renamed over the target; then the directory is
// synced. A reader sees either the old file or the new one, never a mix.

#include <string>
#include <string_view>

namespace hk::common {

// Writes `contents` to `path` atomically. Throws std::runtime_error naming the path and the
// system error when any step fails; on failure the target is left as it was and the temporary
// file is removed. `mode`: the new file's permissions (before the umask; 0600 for a secret). Not
// real-time safe (allocates, blocks on I/O).
void write_file_atomically(const std::string& path, std::string_view contents,
                           unsigned mode = 0644);

// Removes the temporary files that write_file_atomically(path, ...) left behind when its process
// died mid-write (kill -9, power loss): PATH.tmp.PID in PATH's directory, for a PID that is no
// longer a running process. Files of other names, and those of live processes, are kept. Returns
// how many were removed; a directory that cannot be read removes nothing.
int remove_orphaned_temporaries(const std::string& path);

// Reads the whole file. Throws std::runtime_error naming the path when it cannot be read, or
// when it holds more than `max_bytes` (nothing beyond that is read).
std::string read_file(const std::string& path, std::size_t max_bytes = std::size_t(1) << 30);

}  // namespace hk::common
