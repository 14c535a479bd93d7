// SPDX-License-Identifier: Apache-2.0
#pragma once
// How a library reports what it cannot return to its caller (a checkpoint that failed on its own
// thread, gnuplot that failed in the background): one process-wide sink. Until a program installs
// its own (a daemon's configure_log() routes it to the daemon's log, daemon_log.hpp), lines go to
// stderr. Thread-safe; not for a real-time thread (it formats and writes).

#include <cstdarg>

namespace hk::common {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

using LibraryLogSink = void (*)(LogLevel level, const char* line);

void set_library_log_sink(LibraryLogSink sink);

void library_log(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

}  // namespace hk::common
