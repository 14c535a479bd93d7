#include "hk/common/fastdds_log.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <memory>
#include <mutex>

#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/rate_limited_log.hpp"

namespace hk::common {
namespace {

namespace fdds = eprosima::fastdds::dds;

class RateLimitedConsumer : public fdds::LogConsumer {
 public:
  explicit RateLimitedConsumer(const std::string& prefix) : log_(prefix + ": fast-dds") {}

  void Consume(const fdds::Log::Entry& entry) override {
    const char* kind = entry.kind == fdds::Log::Kind::Error     ? "Error"
                       : entry.kind == fdds::Log::Kind::Warning ? "Warning"
                                                                : "Info";
    char key[64];
    std::snprintf(key, sizeof key, "%s %s",
                  entry.context.category != nullptr ? entry.context.category : "?", kind);
    log_.event(monotonic_ns(), key, "%s", entry.message.c_str());
  }

 private:
  RateLimitedLog log_;
};

}  // namespace

void route_fastdds_log(const std::string& prefix) {
  static std::once_flag once;
  std::call_once(once, [&] {
    fdds::Log::ClearConsumers();
    fdds::Log::RegisterConsumer(std::make_unique<RateLimitedConsumer>(prefix));
  });
}

}  // namespace hk::common
