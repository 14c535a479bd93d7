// SPDX-License-Identifier: Apache-2.0
#include "hk/common/library_log.hpp"

#include <atomic>
#include <cstdio>

namespace hk::common {
namespace {

void stderr_line(LogLevel, const char* line) { std::fprintf(stderr, "%s\n", line); }

std::atomic<LibraryLogSink> sink{&stderr_line};

}  // namespace

void set_library_log_sink(LibraryLogSink s) { sink = s != nullptr ? s : &stderr_line; }

void library_log(LogLevel level, const char* format, ...) {
  char line[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  sink.load()(level, line);
}

}  // namespace hk::common
