// SPDX-License-Identifier: Apache-2.0
#pragma once
// The parameter service: runtime requests (what arrives on hk/params) applied to a controller. A
// request sets a table parameter, or the controller matrix C (m x n, row-major values) or bias h
// (m values) itself (Experiment I fixes C and modulates h), or re-initialises the controller. It
// applies at once, or at a given controller step (so that scenarios are exact in lockstep):
// apply_due() runs it just before that step. Requests that arrive before the controller exists
// (no sensor frame yet) are held and released by release_held() when it starts. Get and list are
// answered from the table.
//
// Every request gets a status: applied, scheduled, or rejected with the reason. A request is
// checked when it arrives, as far as it can be then: the name, the value against the table (a
// start-up parameter only at step 0), C and h finite and within +-kMatrixValueMax, and their shape
// once n and m are known. Held and scheduled requests share one queue of at most kMaxPending
// entries; a request beyond it is refused (kQueueFull), so a peer cannot grow the memory.
//
// Real-time safe once warmed up: the queue's slots are allocated at construction, statuses are
// fixed-size, and reserve_values(m * n) (called when the controller starts) gives every slot room
// for a C request, so handle(), release_held() and apply_due() do not allocate. The caller's
// status list must have room for kMaxStatusesPerCall entries (reserve it once).

#include <cstdint>
#include <string_view>
#include <vector>

#include "hk/common/fixed_text.hpp"
#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::controller {

enum class ParameterAction { kSet, kGet, kList, kReinitialize };

// "C" and "h": set as matrices (their values row-major), not through the parameter table.
bool is_matrix_parameter(std::string_view name);

// A parameter name fits the wire's hk::ParameterName (31 characters).
using ParameterName = hk::common::FixedText<32>;

struct ParameterRequest {
  ParameterAction action = ParameterAction::kSet;
  std::uint64_t id = 0;
  ParameterName name;
  double value = 0.0;
  std::vector<double> values;       // for "C" and "h"
  std::int64_t apply_at_step = -1;  // -1: at once
};

struct RequestStatus {
  std::uint64_t id = 0;
  ParameterName name;
  ParameterOutcome result = ParameterOutcome::kApplied;
  double value = 0.0;  // the value now in force (the requested one when rejected)
  double min_value = 0.0;
  double max_value = 0.0;
  ReasonText reason;
  std::uint64_t step = 0;  // the controller step at which it was handled
};

class ParameterRequests {
 public:
  static constexpr std::size_t kMaxPending = 64;
  static constexpr double kMatrixValueMax = 100.0;  // bound on each entry of C and h
  static constexpr std::size_t kMaxStatusesPerCall = kMaxPending + kParameterCount;
  // How far ahead a request may be scheduled (about 23 days at 50 Hz): a request for a step beyond
  // would hold a queue slot for good.
  static constexpr std::int64_t kMaxStepsAhead = 100'000'000;

  ParameterRequests();

  // Gives every queue slot room for `count` matrix values (m * n once the controller starts), so
  // that queueing a C or h request of the controller's shape does not allocate.
  void reserve_values(std::size_t count);

  // Any request, with its statuses appended to `out`: a set is held while there is no controller
  // (nullptr: no sensor frame yet), else applied or scheduled; get and list are answered from the
  // table (one status per parameter; before the controller exists, one refusal). Returns true
  // for an accepted re-initialisation (value 1, at once): the queue is emptied, the caller drops
  // the controller, and the next sensor frame starts a new one.
  bool handle(HomeokineticController* controller, const ParameterRequest& request,
              std::vector<RequestStatus>& out);
  // Applies or schedules `request` at the controller's current step.
  RequestStatus submit(HomeokineticController& controller, const ParameterRequest& request);
  // Before the controller exists: checks what can be checked and holds the request.
  RequestStatus hold(const ParameterRequest& request);
  // Submits every held request to the controller that has just started, in order of arrival;
  // their statuses (applied, scheduled or rejected) are appended.
  void release_held(HomeokineticController& controller, std::vector<RequestStatus>& statuses);
  // Applies every scheduled request whose step has come, in order of arrival.
  void apply_due(HomeokineticController& controller, std::vector<RequestStatus>& statuses);
  std::size_t pending() const { return count_; }

 private:
  struct Pending {
    ParameterRequest request;
    bool held = false;  // waiting for the controller to start
  };
  RequestStatus apply(HomeokineticController& controller, const ParameterRequest& request) const;
  RequestStatus queue(const ParameterRequest& request, bool held, std::uint64_t step);
  void remove(std::size_t index);  // keeps the order of arrival, without allocating
  std::vector<Pending> pending_;   // kMaxPending slots; the first count_ are in use, oldest first
  std::size_t count_ = 0;
};

// The status of one table parameter as it is now (for list and get requests).
RequestStatus describe_parameter(const HomeokineticController& controller,
                                 const ParameterSpec& spec, std::uint64_t id);

}  // namespace hk::controller
