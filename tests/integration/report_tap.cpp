// SPDX-License-Identifier: Apache-2.0
// Test peer for the monitor's integration test: taps hk/monitor_report and the monitor's
// hk/health like any other DDS tool would, for --watch seconds, and prints what it saw:
//   reports ROBOT COUNT last_step LAST det_A DET channels K
//   health ROBOT COUNT
//
//   hk_test_report_tap [--watch 5] [--domain D]

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "hk/common/dds_participant.hpp"
#include "hk/common/fixed_rate_loop.hpp"
#include "hk/common/topic_names.hpp"
#include "hk/common/topic_qos.hpp"
#include "observationPubSubTypes.h"

int main(int argc, char** argv) {
  std::string profile = "default";
  int domain = 0;
  double watch_s = 5.0;
  CLI::App app{"Test peer: counts hk/monitor_report and monitor health samples.",
               "hk_test_report_tap"};
  app.add_option("--domain", domain);
  app.add_option("--profile", profile);
  app.add_option("--watch", watch_s, "seconds to listen");
  CLI11_PARSE(app, argc, argv);
  hk::common::DdsParticipant participant(domain, profile, "hk_test_report_tap");
  hk::common::TopicReader<hk::MonitorReport, hk::MonitorReportPubSubType> reports(
      participant, hk::topics::kMonitorReport, hk::topics::kEveryRobot,
      hk::common::state_reader_qos());
  hk::common::TopicReader<hk::DaemonHealth, hk::DaemonHealthPubSubType> health(
      participant, hk::topics::kHealth, hk::topics::kEveryRobot, hk::common::state_reader_qos());
  std::map<std::string, int> report_count, health_count;
  std::map<std::string, hk::MonitorReport> last;
  hk::MonitorReport r;
  hk::DaemonHealth h;
  const std::int64_t end = hk::common::monotonic_ns() + static_cast<std::int64_t>(watch_s * 1e9);
  while (hk::common::monotonic_ns() < end) {
    reports.wait(std::chrono::milliseconds(50));
    while (reports.take(r)) {
      ++report_count[r.robot().to_string()];
      last[r.robot().to_string()] = r;
    }
    while (health.take(h)) {
      if (h.daemon().to_string() == "monitor") ++health_count[h.robot().to_string()];
    }
  }
  for (const auto& [robot, count] : report_count) {
    const auto& l = last[robot];
    std::printf("reports %s %d last_step %llu det_A %.6g channels %zu\n", robot.c_str(), count,
                static_cast<unsigned long long>(l.step()), l.det_A(),
                l.dominant_frequency_hz().size());
  }
  for (const auto& [robot, count] : health_count)
    std::printf("health %s %d\n", robot.c_str(), count);
  return 0;
}
