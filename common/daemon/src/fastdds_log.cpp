// SPDX-License-Identifier: Apache-2.0
#include "hk/common/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>
#include <string_view>

#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/robot_name.hpp"

namespace hk::common {
namespace {

namespace fdds = eprosima::fastdds::dds;

// Never destroyed: Fast DDS's logging thread may still consume entries while statics are torn
// down at exit.
RateLimitedLog* fastdds_log = nullptr;

class RateLimitedConsumer : public fdds::LogConsumer {
 public:
  void Consume(const fdds::Log::Entry& entry) override {
    const char* kind = entry.kind == fdds::Log::Kind::Error     ? "Error"
                       : entry.kind == fdds::Log::Kind::Warning ? "Warning"
                                                                : "Info";
    char key[64];
    std::snprintf(key, sizeof key, "%s %s",
                  entry.context.category != nullptr ? entry.context.category : "?", kind);
    // Fast DDS quotes what remote participants announce (topic, type and partition names):
    // control characters and long text are escaped and cut like any other wire text.
    std::string_view message = entry.message;
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
      message.remove_suffix(1);
    }
    fastdds_log->event(monotonic_ns(), key, "%s", log_excerpt(message, 240).c_str());
  }
};

}  // namespace

void route_fastdds_log(const std::string& prefix) {
  static std::once_flag once;
  std::call_once(once, [&] {
    fastdds_log = new RateLimitedLog(prefix + ": fast-dds");
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<RateLimitedConsumer>());
  });
}

void tick_fastdds_log(std::int64_t now_ns) {
  if (fastdds_log != nullptr) fastdds_log->tick(now_ns);
}

}  // namespace hk::common
