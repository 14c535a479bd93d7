// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/parameter_requests.hpp"

#include <algorithm>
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
        s.reason.format("%s needs %zu values (%zu x %zu%s), got %zu", r.name.c_str(), rows * cols,
                        rows, cols, is_c ? ", row-major" : "", r.values.size());
        return s;
      }
    } else if (r.values.empty()) {
      s.result = ParameterOutcome::kWrongShape;
      s.reason.format("%s needs values", r.name.c_str());
      return s;
    }
    for (double v : r.values) {
      if (!std::isfinite(v)) {
        s.result = ParameterOutcome::kNotANumber;
        s.reason.format("%s values must be finite numbers", r.name.c_str());
        return s;
      }
      if (std::abs(v) > ParameterRequests::kMatrixValueMax) {
        s.result = ParameterOutcome::kOutOfRange;
        s.reason.format("%s values must lie in [-100, 100]", r.name.c_str());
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

ParameterRequests::ParameterRequests() : pending_(kMaxPending) {}

void ParameterRequests::reserve_values(std::size_t count) {
  for (auto& p : pending_) p.request.values.reserve(count);
}

bool ParameterRequests::handle(HomeokineticController* controller, const ParameterRequest& r,
                               std::vector<RequestStatus>& out) {
  if (r.action == ParameterAction::kReinitialize) {
    RequestStatus s = status_for(r, controller != nullptr ? controller->state().step : 0);
    if (r.value != 1.0) {
      s.result = ParameterOutcome::kOutOfRange;
      s.reason = "reinitialize takes the value 1";
    } else if (r.apply_at_step >= 0) {
      s.result = ParameterOutcome::kOutOfRange;
      s.reason = "reinitialize applies at once, not at a step";
    } else {
      s.reason.format(
          "the controller starts afresh from the next sensor frame; %zu pending "
          "request(s) dropped",
          count_);
      count_ = 0;  // requests for the old controller's steps do not carry over
    }
    out.push_back(s);
    return s.result == ParameterOutcome::kApplied;
  }
  if (r.action == ParameterAction::kSet) {
    // Held: applied (or refused, with a second status) when the first sensor frame starts the
    // controller; the operator hears now that it was received, or why it was refused.
    out.push_back(controller != nullptr ? submit(*controller, r) : hold(r));
    return false;
  }
  if (controller == nullptr) {
    RequestStatus s = status_for(r, 0);
    s.result = ParameterOutcome::kNotAtRuntime;
    s.reason = "the controller has not started: no sensor frame yet";
    out.push_back(s);
    return false;
  }
  for (const auto& spec : parameter_table()) {
    if (r.action == ParameterAction::kList || spec.name == r.name) {
      out.push_back(describe_parameter(*controller, spec, r.id));
    }
  }
  if (r.action == ParameterAction::kGet && find_parameter(r.name) == nullptr) {
    RequestStatus s = status_for(r, controller->state().step);
    s.result = ParameterOutcome::kUnknownName;
    s.reason.format("unknown parameter '%s' (C and h are published on hk/state)", r.name.c_str());
    out.push_back(s);
  }
  return false;
}

RequestStatus describe_parameter(const HomeokineticController& controller,
                                 const ParameterSpec& spec, std::uint64_t id) {
  RequestStatus s;
  s.id = id;
  s.name = spec.name;
  s.value = spec.get(controller.params());
  s.min_value = spec.min_value;
  s.max_value = spec.max_value;
  s.reason = spec.description;
  s.step = controller.state().step;
  return s;
}

RequestStatus ParameterRequests::apply(HomeokineticController& controller,
                                       const ParameterRequest& r) const {
  RequestStatus s = check(r, controller.params(), phase_of(controller), controller.sensors(),
                          controller.motors(), controller.state().step);
  if (s.result != ParameterOutcome::kApplied) return s;
  if (r.name == "C") {
    controller.set_controller_matrix(r.values.data(), r.values.size());
    return s;
  }
  if (r.name == "h") {
    controller.set_controller_bias(r.values.data(), r.values.size());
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
  if (r.apply_at_step > static_cast<std::int64_t>(step) + kMaxStepsAhead) {
    s.result = ParameterOutcome::kOutOfRange;
    s.reason.format("step %lld is more than %lld steps ahead",
                    static_cast<long long>(r.apply_at_step),
                    static_cast<long long>(kMaxStepsAhead));
    return s;
  }
  if (count_ >= kMaxPending) {
    s.result = ParameterOutcome::kQueueFull;
    s.reason.format("%zu requests wait already (the most one controller holds); send it later",
                    kMaxPending);
    return s;
  }
  Pending& slot = pending_[count_++];
  slot.request.action = r.action;
  slot.request.id = r.id;
  slot.request.name = r.name;
  slot.request.value = r.value;
  slot.request.values.assign(r.values.begin(), r.values.end());  // within reserve_values()
  slot.request.apply_at_step = r.apply_at_step;
  slot.held = held;
  s.result = ParameterOutcome::kScheduled;
  if (held) {
    s.reason = "held until the first sensor frame starts the controller";
  } else {
    s.reason.format("applies at step %lld", static_cast<long long>(r.apply_at_step));
  }
  return s;
}

void ParameterRequests::remove(std::size_t index) {
  // The removed slot (and its buffers) moves to the end by swaps: no allocation.
  std::rotate(pending_.begin() + static_cast<std::ptrdiff_t>(index),
              pending_.begin() + static_cast<std::ptrdiff_t>(index) + 1,
              pending_.begin() + static_cast<std::ptrdiff_t>(count_));
  --count_;
}

RequestStatus ParameterRequests::submit(HomeokineticController& controller,
                                        const ParameterRequest& r) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  if (r.apply_at_step < 0 || r.apply_at_step == step) return apply(controller, r);
  if (r.apply_at_step < step) {
    RequestStatus s = status_for(r, controller.state().step);
    s.result = ParameterOutcome::kStepPassed;
    s.reason.format("step %lld has passed (now at step %lld)",
                    static_cast<long long>(r.apply_at_step), static_cast<long long>(step));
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
  const auto step = static_cast<std::int64_t>(controller.state().step);
  for (std::size_t i = 0; i < count_;) {
    Pending& p = pending_[i];
    if (!p.held) {
      ++i;
      continue;
    }
    const ParameterRequest& r = p.request;
    if (r.apply_at_step > step) {
      // For a later step: checked as a scheduled request, and it keeps its place in the queue.
      RequestStatus s = check(r, controller.params(), ParameterPhase::kRuntime,
                              controller.sensors(), controller.motors(), controller.state().step);
      if (s.result == ParameterOutcome::kApplied) {
        p.held = false;
        s.result = ParameterOutcome::kScheduled;
        s.reason.format("applies at step %lld", static_cast<long long>(r.apply_at_step));
        statuses.push_back(s);
        ++i;
        continue;
      }
      statuses.push_back(s);
    } else {
      statuses.push_back(submit(controller, r));
    }
    remove(i);
  }
}

void ParameterRequests::apply_due(HomeokineticController& controller,
                                  std::vector<RequestStatus>& statuses) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  for (std::size_t i = 0; i < count_;) {
    if (!pending_[i].held && pending_[i].request.apply_at_step <= step) {
      statuses.push_back(apply(controller, pending_[i].request));
      remove(i);
    } else {
      ++i;
    }
  }
}

}  // namespace hk::controller
