// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/parameter_requests.hpp"

#include <cmath>

namespace hk::controller {

bool is_matrix_parameter(std::string_view name) { return name == "C" || name == "h"; }

namespace {

RequestStatus status_for(const ParameterRequest& r, std::uint64_t step) {
  RequestStatus s;
  s.id = r.id;
  s.name = r.name;
  s.value = r.value;
  s.step = step;
  return s;
}

// Everything that can be said of a request before it applies, with `params` standing for the
// parameters it will meet, `phase` for when it applies, and n, m the controller's dimensions (0:
// not known yet). kApplied means "no objection".
RequestStatus check(const ParameterRequest& r, const ControllerParams& params, ParameterPhase phase,
                    int n, int m, std::uint64_t step) {
  RequestStatus s = status_for(r, step);
  s.result = ParameterOutcome::kApplied;
  if (is_matrix_parameter(r.name)) {
    const bool is_c = r.name == "C";
    s.min_value = -ParameterRequests::kMatrixValueMax;
    s.max_value = ParameterRequests::kMatrixValueMax;
    if (n > 0 && m > 0) {
      const auto rows = static_cast<std::size_t>(m);
      const auto cols = is_c ? static_cast<std::size_t>(n) : 1;
      if (r.values.size() != rows * cols) {
        s.result = ParameterOutcome::kWrongShape;
        s.reason = r.name + " needs " + std::to_string(rows * cols) + " values (" +
                   std::to_string(rows) + " x " + std::to_string(cols) +
                   (is_c ? ", row-major" : "") + "), got " + std::to_string(r.values.size());
        return s;
      }
    } else if (r.values.empty()) {
      s.result = ParameterOutcome::kWrongShape;
      s.reason = r.name + " needs values";
      return s;
    }
    for (double v : r.values) {
      if (!std::isfinite(v)) {
        s.result = ParameterOutcome::kNotANumber;
        s.reason = r.name + " values must be finite numbers";
        return s;
      }
      if (std::abs(v) > ParameterRequests::kMatrixValueMax) {
        s.result = ParameterOutcome::kOutOfRange;
        s.reason = r.name + " values must lie in [-100, 100]";
        return s;
      }
    }
    return s;
  }
  const ParameterSpec* spec = find_parameter(r.name);
  if (spec != nullptr) {
    s.min_value = spec->min_value;
    s.max_value = spec->max_value;
  }
  ControllerParams trial = params;
  const SetResult set = set_parameter(trial, r.name, r.value, phase);
  s.result = set.outcome;
  s.reason = set.reason;
  return s;
}

ParameterPhase phase_of(const HomeokineticController& c) {
  return c.state().step == 0 ? ParameterPhase::kStartUp : ParameterPhase::kRuntime;
}

}  // namespace

void ParameterRequests::handle(HomeokineticController* controller, const ParameterRequest& r,
                               std::vector<RequestStatus>& out) {
  if (r.action == ParameterAction::kSet) {
    // Held: applied (or refused, with a second status) when the first sensor frame starts the
    // controller; the operator hears now that it was received, or why it was refused.
    out.push_back(controller != nullptr ? submit(*controller, r) : hold(r));
    return;
  }
  if (controller == nullptr) {
    RequestStatus s = status_for(r, 0);
    s.result = ParameterOutcome::kNotAtRuntime;
    s.reason = "the controller has not started: no sensor frame yet";
    out.push_back(s);
    return;
  }
  for (const auto& spec : parameter_table()) {
    if (r.action == ParameterAction::kList || spec.name == r.name) {
      out.push_back(describe_parameter(*controller, spec, r.id));
    }
  }
  if (r.action == ParameterAction::kGet && find_parameter(r.name) == nullptr) {
    RequestStatus s = status_for(r, controller->state().step);
    s.result = ParameterOutcome::kUnknownName;
    s.reason = "unknown parameter '" + r.name + "' (C and h are published on hk/state)";
    out.push_back(s);
  }
}

RequestStatus describe_parameter(const HomeokineticController& controller,
                                 const ParameterSpec& spec, std::uint64_t id) {
  RequestStatus s;
  s.id = id;
  s.name = std::string(spec.name);
  s.value = spec.get(controller.params());
  s.min_value = spec.min_value;
  s.max_value = spec.max_value;
  s.reason = std::string(spec.description);
  s.step = controller.state().step;
  return s;
}

RequestStatus ParameterRequests::apply(HomeokineticController& controller,
                                       const ParameterRequest& r) const {
  RequestStatus s = check(r, controller.params(), phase_of(controller), controller.sensors(),
                          controller.motors(), controller.state().step);
  if (s.result != ParameterOutcome::kApplied) return s;
  if (r.name == "C") {
    const auto rows = static_cast<std::size_t>(controller.motors());
    const auto cols = static_cast<std::size_t>(controller.sensors());
    Eigen::MatrixXd C(rows, cols);
    for (std::size_t i = 0; i < rows; ++i) {
      for (std::size_t j = 0; j < cols; ++j) C(i, j) = r.values[i * cols + j];
    }
    controller.set_controller_matrix(C);
    return s;
  }
  if (r.name == "h") {
    controller.set_controller_bias(
        Eigen::Map<const Eigen::VectorXd>(r.values.data(), controller.motors()));
    return s;
  }
  const SetResult set = controller.set_parameter(r.name, r.value);
  s.result = set.outcome;
  s.reason = set.reason;
  if (set.applied()) s.value = find_parameter(r.name)->get(controller.params());
  return s;
}

RequestStatus ParameterRequests::queue(const ParameterRequest& r, bool held, std::uint64_t step) {
  RequestStatus s = status_for(r, step);
  if (pending_.size() >= kMaxPending) {
    s.result = ParameterOutcome::kQueueFull;
    s.reason = std::to_string(kMaxPending) +
               " requests wait already (the most one controller holds); send it later";
    return s;
  }
  pending_.push_back(Pending{r, held});
  s.result = ParameterOutcome::kScheduled;
  s.reason = held ? "held until the first sensor frame starts the controller"
                  : "applies at step " + std::to_string(r.apply_at_step);
  return s;
}

RequestStatus ParameterRequests::submit(HomeokineticController& controller,
                                        const ParameterRequest& r) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  if (r.apply_at_step < 0 || r.apply_at_step == step) return apply(controller, r);
  if (r.apply_at_step < step) {
    RequestStatus s = status_for(r, controller.state().step);
    s.result = ParameterOutcome::kStepPassed;
    s.reason = "step " + std::to_string(r.apply_at_step) + " has passed (now at step " +
               std::to_string(step) + ")";
    return s;
  }
  // Applies at a later step, so at runtime: check it now, not when its step comes.
  const RequestStatus s = check(r, controller.params(), ParameterPhase::kRuntime,
                                controller.sensors(), controller.motors(), controller.state().step);
  if (s.result != ParameterOutcome::kApplied) return s;
  return queue(r, false, controller.state().step);
}

RequestStatus ParameterRequests::hold(const ParameterRequest& r) {
  const ParameterPhase phase =
      r.apply_at_step <= 0 ? ParameterPhase::kStartUp : ParameterPhase::kRuntime;
  const RequestStatus s = check(r, ControllerParams{}, phase, 0, 0, 0);
  if (s.result != ParameterOutcome::kApplied) return s;
  return queue(r, true, 0);
}

void ParameterRequests::release_held(HomeokineticController& controller,
                                     std::vector<RequestStatus>& statuses) {
  std::vector<Pending> held;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->held) {
      held.push_back(std::move(*it));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  for (const auto& p : held) statuses.push_back(submit(controller, p.request));
}

void ParameterRequests::apply_due(HomeokineticController& controller,
                                  std::vector<RequestStatus>& statuses) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!it->held && it->request.apply_at_step <= step) {
      statuses.push_back(apply(controller, it->request));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace hk::controller
