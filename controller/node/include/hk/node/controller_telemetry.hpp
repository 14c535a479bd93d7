// SPDX-License-Identifier: Apache-2.0
#pragma once
// Everything of hk-controller that is not real-time work, on the telemetry thread
// (DaemonTelemetry): it publishes hk/state, hk/health and hk/param_status, writes the CSV records,
// writes the log, and takes the parameter requests of hk/params, checks what can be checked
// without the controller (robot, size), and hands them to the loop ready to apply.
//
// A robot of a fleet shares the fleet's thread: built with `shared`, it has no thread of its own,
// and the fleet's thread runs serve() and serve_second() of each of its robots.
//
// The loop's side (post_*, take_request, log) is real-time safe once shape() has sized the slots
// for the controller's n and m: it copies into preallocated slots of bounded queues
// (HandoffQueue). In realtime mode a full queue drops and counts (the loop never waits); in
// lockstep it waits, so that nothing is lost and runs stay deterministic.

#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hk/common/daemon_telemetry.hpp"
#include "hk/common/dds_participant.hpp"
#include "hk/common/fleet_reader.hpp"
#include "hk/common/handoff_queue.hpp"
#include "hk/common/health_publisher.hpp"
#include "hk/common/rate_limited_log.hpp"
#include "hk/common/writer_quota.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "hk/controller/parameter_requests.hpp"
#include "hk/node/controller_node_config.hpp"
#include "loopPubSubTypes.h"
#include "observationPubSubTypes.h"
#include "paramsPubSubTypes.h"
#include "statePubSubTypes.h"

namespace hk::node {

// What the loop says about itself once a second (the health note is made from it off the loop).
struct ControllerHealth {
  hk::common::HealthFigures figures;
  bool started = false;     // a controller exists (n and m known)
  bool seen_frame = false;  // a sensor frame has come
  bool frozen = false;      // learning frozen: no frames for the sensor deadline
};

// One learnt-from step for the CSV records.
struct StepRecord {
  std::uint64_t step = 0;
  std::vector<double> x, y;
  double E = 0;
};

class ControllerTelemetry {
 public:
  static constexpr std::size_t kStates = 64, kStatuses = 256, kRecords = 256, kRequests = 16;

  // `shared`: the thread of the fleet this robot belongs to (it must outlive this object, and
  // start after it); nullptr: a thread of its own.
  ControllerTelemetry(const ControllerNodeConfig& config, hk::common::DdsParticipant& participant,
                      hk::common::DaemonTelemetry* shared = nullptr);
  ~ControllerTelemetry();

  // Before start(): the robot's sensor reader counters for the health note (a thread-safe call).
  // Its rejections are logged through rejections().
  void watch(std::function<hk::common::PinnedReaderCounters()> counters) {
    counters_ = std::move(counters);
  }
  // Starts the thread of its own (a shared one is started by its fleet).
  void start();
  // Runs the last work (the last samples and lines go out) and joins the thread of its own (a
  // shared thread is stopped by its fleet first); then waits up to `acknowledgments` for the
  // operators to acknowledge the last parameter answers.
  void stop(std::chrono::nanoseconds acknowledgments = std::chrono::seconds(1));
  // On the shared thread: the work of each wake-up, and of each second.
  void serve(std::int64_t now_ns) { work(now_ns); }
  void serve_second(std::int64_t now_ns) { each_second(now_ns); }

  // --- the loop's side ---
  // At a controller's start (not real-time: it sizes the slots for n and m).
  void shape(int sensors, int motors);
  void post_state(const hk::controller::HomeokineticController& c, std::uint64_t sensor_seq,
                  bool frozen, std::uint64_t rejected_frames);
  void post_record(std::uint64_t step, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                   double E);
  // Statuses to publish; refusals of set requests are also logged (rate-limited).
  void post_statuses(const std::vector<hk::controller::RequestStatus>& statuses,
                     hk::controller::ParameterAction action);
  void post_health(const ControllerHealth& health);
  // The next checked request, ready for ParameterRequests::handle().
  bool take_request(hk::controller::ParameterRequest& request);
  // Once a pass of the loop: wakes the thread if anything was posted or taken (one wake-up a
  // pass, not one a record).
  void end_of_pass();
  // Real-time safe: a line of this robot ("hk-controller: NAME: ...").
  void log(hk::common::LogLevel level, const char* format, ...)
      __attribute__((format(printf, 3, 4)));
  void vlog(hk::common::LogLevel level, const char* format, va_list args) {
    thread_.vlog_as(prefix_, level, format, args);
  }
  // This robot's rate-limited log of rejections (its lines go through the thread's queue).
  hk::common::RateLimitedLog& rejections() { return rejections_; }

  // For the statistics (any thread).
  std::uint64_t requests_seen() const { return requests_seen_.load(); }
  // Of those, dropped unanswered: over their writer's rate (kRequestBurst, kRequestsPerSecond).
  std::uint64_t requests_over_quota() const { return over_quota_.load(); }
  // The most other plants (writers of this robot's sensor frames) seen at once in a health pass.
  int most_other_plants() const { return most_other_plants_.load(); }
  std::uint64_t dropped() const;

 private:
  struct StatusRecord {
    hk::controller::RequestStatus status;
    bool log_refusal = false;
  };
  // A queue half full wakes the thread at once (in lockstep the loop would wait for room).
  template <typename T>
  void wake_if_filling(const hk::common::HandoffQueue<T>& queue) {
    if (queue.size() * 2 >= queue.capacity()) thread_.wake();
  }
  void work(std::int64_t now_ns);
  void each_second(std::int64_t now_ns);
  void take_parameter_requests();
  void publish_status(const hk::controller::RequestStatus& s);
  void publish_health(const ControllerHealth& health, std::int64_t now_ns);
  static std::FILE* open_record(const std::string& path);

  const ControllerNodeConfig& config_;
  std::function<hk::common::PinnedReaderCounters()> counters_;
  hk::common::HandoffWait wait_;
  std::unique_ptr<hk::common::DaemonTelemetry> own_thread_;  // none when shared
  hk::common::DaemonTelemetry& thread_;
  const std::string prefix_;  // "hk-controller: NAME: "
  hk::common::RateLimitedLog rejections_;
  hk::common::TopicWriter<hk::ControllerState, hk::ControllerStatePubSubType> state_writer_;
  hk::common::TopicWriter<hk::ParameterStatus, hk::ParameterStatusPubSubType> status_writer_;
  hk::common::TopicReader<hk::ParameterUpdate, hk::ParameterUpdatePubSubType> params_reader_;
  hk::common::HealthPublisher health_;

  hk::common::HandoffQueue<hk::ControllerState> states_;
  hk::common::HandoffQueue<StatusRecord> statuses_;
  hk::common::HandoffQueue<StepRecord> records_;
  hk::common::HealthMailbox<ControllerHealth> health_in_;
  hk::common::HandoffQueue<hk::controller::ParameterRequest> requests_;

  // The thread's own copies.
  hk::ControllerState state_out_;
  StatusRecord status_out_;
  StepRecord record_out_;
  hk::ParameterUpdate update_;
  hk::controller::ParameterRequest request_in_;
  bool request_waiting_ = false;  // request_in_ is taken but the hand-over queue was full
  bool params_paused_ = false;    // the reader's condition is detached meanwhile
  std::FILE* sensor_log_ = nullptr;
  std::FILE* motor_log_ = nullptr;
  bool motor_header_written_ = false;
  std::atomic<std::uint64_t> requests_seen_{0}, over_quota_{0};
  // A writer of hk/params may send 64 requests at once (two full schedules), then 16 a second.
  static constexpr double kRequestBurst = 64, kRequestsPerSecond = 16;
  // Samples of hk/params taken in one pass of the thread (take_parameter_requests()).
  static constexpr int kTakesPerPass = 64;
  hk::common::WriterQuota quota_{kRequestBurst, kRequestsPerSecond};
  hk::common::WriterGuid request_writer_{};
  std::int64_t quota_pause_until_ns_ = 0;  // not taking requests until then (a writer over quota)
  std::atomic<int> most_other_plants_{0};
  bool posted_ = false;  // the loop's: something for the thread since the last end_of_pass()
  bool stopped_ = false;
};

}  // namespace hk::node
