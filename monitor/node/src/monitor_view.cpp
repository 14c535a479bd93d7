// SPDX-License-Identifier: Apache-2.0
// hk-monitor's text view: per robot the step, time, rate, E, det A, the dominant frequencies and
// health, redrawn in place on a terminal or one line per robot.
#include <cstdio>
#include <string>

#include "monitored_robot.hpp"

namespace hk::node {
namespace {

using hk::monitor::SpectrumKind;

std::string frequencies(const hk::monitor::RobotAnalysis& a, SpectrumKind kind) {
  std::string s;
  char buf[32];
  for (const auto& f : a.spectra(kind)) {
    std::snprintf(buf, sizeof buf, " %.2f", f->dominant_hz());
    s += buf;
  }
  return s;
}

std::string block(const MonitoredRobot& r) {
  const auto& a = r.monitor->analysis();
  const auto& c = a.counters();
  char line[512];
  std::string out;
  std::snprintf(line, sizeof line,
                "%s: step %llu  t %.1f s  rate %.0f frames/s  E %.3g  det A %.3g  sv ratio "
                "%.3f\n",
                r.name.c_str(), static_cast<unsigned long long>(r.state_step), a.sim_time_s(),
                r.rate_hz, r.E, a.has_model() ? a.model().det : 0.0,
                a.has_model() ? a.model().smallest_over_largest : 0.0);
  out += line;
  out += "  dominant Hz  x:" + frequencies(a, SpectrumKind::kSensors) +
         "  y:" + frequencies(a, SpectrumKind::kMotors) + "\n";
  std::snprintf(line, sizeof line, "  learning %s  missed frames %llu/%llu  repeats %llu",
                r.learning_frozen    ? "frozen"
                : r.learn_controller ? "on"
                                     : "model only",
                static_cast<unsigned long long>(c.missed_sensor_frames),
                static_cast<unsigned long long>(c.missed_motor_frames),
                static_cast<unsigned long long>(c.repeated_frames));
  out += line;
  for (const auto& [daemon, h] : r.health) {
    std::snprintf(line, sizeof line, "  %s: deadline misses %llu rejected %llu", daemon.c_str(),
                  static_cast<unsigned long long>(h.deadline_misses()),
                  static_cast<unsigned long long>(h.rejected_frames()));
    out += line;
  }
  return out + "\n";
}

}  // namespace

// Live: the blocks redrawn in place. Lines: one line per robot ("  " separated parts).
void show_robots(const std::map<std::string, MonitoredRobot>& robots, bool live, int domain) {
  std::string text;
  for (const auto& [name, r] : robots) {
    std::string b = block(r);
    if (!live) {
      b.pop_back();
      for (std::size_t p; (p = b.find("\n  ")) != std::string::npos;) b.replace(p, 3, " | ");
      b += "\n";
    }
    text += b;
  }
  if (robots.empty()) {
    text = "hk-monitor: waiting for robots on domain " + std::to_string(domain) + "\n";
  }
  if (live) std::fputs("\033[H\033[2J", stdout);
  std::fputs(text.c_str(), stdout);
  std::fflush(stdout);
}

}  // namespace hk::node
