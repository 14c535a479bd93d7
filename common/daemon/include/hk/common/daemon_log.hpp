// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemons' log: spdlog, one line per message on stderr, in one of three forms:
//   text     the message as it is ("hk-controller: rob: started: n = 2 ..."), for a terminal
//   journal  the same with the syslog priority in front ("<4>hk-controller: ..."), which journald
//            reads as the line's level (sd-daemon(3)); the default when stderr is the journal
//            (JOURNAL_STREAM is set, as systemd does for a service)
//   json     one JSON object a line: {"time": "...", "level": "warning", "priority": 4,
//            "message": "..."}
// Messages below the level set by --log-level are not written. Thread-safe; not for a real-time
// thread, which hands its lines to a telemetry thread instead (daemon_telemetry.hpp).

#include <cstdarg>
#include <string>

#include "hk/common/library_log.hpp"

namespace hk::common {

enum class LogFormat { kText, kJournal, kJson };

// journal when stderr is the journal (JOURNAL_STREAM set), else text.
LogFormat default_log_format();

// Call once in main, before anything logs (else: info level, the default format). The libraries'
// lines (library_log.hpp) go to this log from then on.
void configure_log(LogLevel level, LogFormat format);

// Whether a message of `level` is written at all.
bool log_enabled(LogLevel level);

void log_line(LogLevel level, const char* line);
void log_printf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));
void log_vprintf(LogLevel level, const char* format, va_list args);

// A RateLimitedLog sink (rate_limited_log.hpp) that writes its lines as warnings.
void warning_sink(void* context, const char* line);
// The same at info level (events a daemon reports as they come, rate-limited: dashboard commands).
void info_sink(void* context, const char* line);

}  // namespace hk::common
