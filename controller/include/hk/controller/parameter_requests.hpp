// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runtime parameter requests (what arrives on hk/params) applied to a controller: a table
// parameter, or the controller matrix C (m x n, row-major values) or bias h (m values) itself
// (Experiment I fixes C and modulates h). A request applies at once, or at a given controller
// step (so that scenarios are exact in lockstep): apply_due() runs it just before that step.
// Requests that arrive before the controller exists (no sensor frame yet) are held and released
// by release_held() when it starts.
//
// Every request gets a status: applied, scheduled, or rejected with the reason. A request is
// checked when it arrives, as far as it can be then: the name, the value against the table (a
// start-up parameter only at step 0), C and h finite and within +-kMatrixValueMax, and their shape
// once n and m are known. Held and scheduled requests share one queue of at most kMaxPending
// entries; a request beyond it is refused (kQueueFull), so a peer cannot grow the memory.
// Not real-time safe (strings, vectors): the daemon calls it between steps.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::controller {

enum class ParameterAction { kSet, kGet, kList };

// "C" and "h": set as matrices (their values row-major), not through the parameter table.
bool is_matrix_parameter(std::string_view name);

struct ParameterRequest {
  ParameterAction action = ParameterAction::kSet;
  std::uint64_t id = 0;
  std::string name;
  double value = 0.0;
  std::vector<double> values;       // for "C" and "h"
  std::int64_t apply_at_step = -1;  // -1: at once
};

struct RequestStatus {
  std::uint64_t id = 0;
  std::string name;
  ParameterOutcome result = ParameterOutcome::kApplied;
  double value = 0.0;  // the value now in force (the requested one when rejected)
  double min_value = 0.0;
  double max_value = 0.0;
  std::string reason;
  std::uint64_t step = 0;  // the controller step at which it was handled
};

class ParameterRequests {
 public:
  static constexpr std::size_t kMaxPending = 64;
  static constexpr double kMatrixValueMax = 100.0;  // bound on each entry of C and h

  ParameterRequests() { pending_.reserve(kMaxPending); }

  // Any request, with its statuses appended to `out`: a set is held while there is no controller
  // (nullptr: no sensor frame yet), else applied or scheduled; get and list are answered from the
  // table (one status per parameter; before the controller exists, one refusal).
  void handle(HomeokineticController* controller, const ParameterRequest& request,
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
  std::size_t pending() const { return pending_.size(); }

 private:
  struct Pending {
    ParameterRequest request;
    bool held;  // waiting for the controller to start
  };
  RequestStatus apply(HomeokineticController& controller, const ParameterRequest& request) const;
  RequestStatus queue(const ParameterRequest& request, bool held, std::uint64_t step);
  std::vector<Pending> pending_;
};

// The status of one table parameter as it is now (for list and get requests).
RequestStatus describe_parameter(const HomeokineticController& controller,
                                 const ParameterSpec& spec, std::uint64_t id);

}  // namespace hk::controller
