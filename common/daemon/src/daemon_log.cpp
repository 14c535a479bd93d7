// SPDX-License-Identifier: Apache-2.0
#include "hk/common/daemon_log.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

namespace hk::common {
namespace {

int syslog_priority(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return 7;
    case spdlog::level::info:
      return 6;
    case spdlog::level::warn:
      return 4;
    case spdlog::level::err:
      return 3;
    default:
      return 2;
  }
}

const char* level_name(spdlog::level::level_enum level) {
  switch (level) {
    case spdlog::level::trace:
    case spdlog::level::debug:
      return "debug";
    case spdlog::level::info:
      return "info";
    case spdlog::level::warn:
      return "warning";
    case spdlog::level::err:
      return "error";
    default:
      return "critical";
  }
}

spdlog::level::level_enum to_spdlog(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return spdlog::level::debug;
    case LogLevel::kInfo:
      return spdlog::level::info;
    case LogLevel::kWarning:
      return spdlog::level::warn;
    case LogLevel::kError:
      break;
  }
  return spdlog::level::err;
}

// One line a message, in the chosen form (see daemon_log.hpp).
class LineFormatter final : public spdlog::formatter {
 public:
  explicit LineFormatter(LogFormat format) : format_(format) {}
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const std::string_view text(msg.payload.data(), msg.payload.size());
    if (format_ == LogFormat::kJson) {
      char time[40];
      const auto since = msg.time.time_since_epoch();
      const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since);
      const auto micros = std::chrono::duration_cast<std::chrono::microseconds>(since - seconds);
      const std::time_t t = seconds.count();
      std::tm utc{};
      gmtime_r(&t, &utc);
      const std::size_t n = std::strftime(time, sizeof time, "%Y-%m-%dT%H:%M:%S", &utc);
      std::snprintf(time + n, sizeof time - n, ".%06ldZ", static_cast<long>(micros.count()));
      const nlohmann::json line = {{"time", time},
                                   {"level", level_name(msg.level)},
                                   {"priority", syslog_priority(msg.level)},
                                   {"message", std::string(text)}};
      // Invalid UTF-8 from a remote name is replaced, never a thrown exception.
      const std::string out = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      dest.append(out.data(), out.data() + out.size());
    } else {
      if (format_ == LogFormat::kJournal) {
        const char prefix[] = {'<', static_cast<char>('0' + syslog_priority(msg.level)), '>'};
        dest.append(prefix, prefix + 3);
      }
      dest.append(text.data(), text.data() + text.size());
    }
    dest.push_back('\n');
  }
  std::unique_ptr<spdlog::formatter> clone() const override {
    return std::make_unique<LineFormatter>(format_);
  }

 private:
  LogFormat format_;
};

std::mutex g_mutex;
std::shared_ptr<spdlog::logger> g_logger;

spdlog::logger& logger() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_logger) {
    g_logger =
        std::make_shared<spdlog::logger>("hk", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    g_logger->set_formatter(std::make_unique<LineFormatter>(default_log_format()));
    g_logger->set_level(spdlog::level::info);
    g_logger->flush_on(spdlog::level::trace);  // every line at once: nothing lost on a crash
  }
  return *g_logger;
}

}  // namespace

LogFormat default_log_format() {
  const char* journal = std::getenv("JOURNAL_STREAM");
  return journal != nullptr && *journal != '\0' ? LogFormat::kJournal : LogFormat::kText;
}

void configure_log(LogLevel level, LogFormat format) {
  spdlog::logger& l = logger();
  l.set_formatter(std::make_unique<LineFormatter>(format));
  l.set_level(to_spdlog(level));
  set_library_log_sink(&log_line);
}

bool log_enabled(LogLevel level) { return logger().should_log(to_spdlog(level)); }

void log_line(LogLevel level, const char* line) {
  logger().log(to_spdlog(level), spdlog::string_view_t(line));
}

void log_vprintf(LogLevel level, const char* format, va_list args) {
  if (!log_enabled(level)) return;
  char line[1024];
  std::vsnprintf(line, sizeof line, format, args);
  log_line(level, line);
}

void log_printf(LogLevel level, const char* format, ...) {
  va_list args;
  va_start(args, format);
  log_vprintf(level, format, args);
  va_end(args);
}

void warning_sink(void*, const char* line) { log_line(LogLevel::kWarning, line); }
void info_sink(void*, const char* line) { log_line(LogLevel::kInfo, line); }

}  // namespace hk::common
