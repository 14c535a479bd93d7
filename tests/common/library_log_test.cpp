// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "hk/common/library_log.hpp"
#include "hk/common/rate_limited_log.hpp"

namespace {

std::vector<std::pair<hk::common::LogLevel, std::string>> captured;

void capture(hk::common::LogLevel level, const char* line) { captured.emplace_back(level, line); }

}  // namespace

TEST_CASE("LibraryLinesGoToTheSinkTheProgramInstalled", "[library_log]") {
  captured.clear();
  hk::common::set_library_log_sink(&capture);
  hk::common::library_log(hk::common::LogLevel::kError, "checkpoint %s not written", "ck.json");
  hk::common::RateLimitedLog log("hk-test");  // its default sink is the library log's
  log.event(0, "rejected frame", "x[0] is %s", "NaN");
  hk::common::set_library_log_sink(nullptr);  // back to stderr
  REQUIRE(captured.size() == 2);
  CHECK(captured[0].first == hk::common::LogLevel::kError);
  CHECK(captured[0].second == "checkpoint ck.json not written");
  CHECK(captured[1].first == hk::common::LogLevel::kWarning);
  CHECK(captured[1].second.find("x[0] is NaN") != std::string::npos);
}

TEST_CASE("ALibraryLineLongerThanItsBufferIsCutNotOverrun", "[library_log]") {
  captured.clear();
  hk::common::set_library_log_sink(&capture);
  const std::string long_text(5000, 'a');
  hk::common::library_log(hk::common::LogLevel::kInfo, "%s", long_text.c_str());
  hk::common::set_library_log_sink(nullptr);
  REQUIRE(captured.size() == 1);
  CHECK(captured[0].second.size() == 1023);
}
