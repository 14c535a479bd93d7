#include "hk/controller/parameter_requests.hpp"

#include <cmath>

namespace hk::controller {
namespace {

RequestResult result_of(SetOutcome outcome) {
  switch (outcome) {
    case SetOutcome::kApplied:
      return RequestResult::kApplied;
    case SetOutcome::kUnknownName:
      return RequestResult::kUnknownName;
    case SetOutcome::kNotANumber:
      return RequestResult::kNotANumber;
    case SetOutcome::kOutOfRange:
      return RequestResult::kOutOfRange;
    case SetOutcome::kNotAtRuntime:
      break;
  }
  return RequestResult::kNotAtRuntime;
}

bool is_matrix_name(const std::string& name) { return name == "C" || name == "h"; }

RequestStatus status_for(const ParameterRequest& r, const HomeokineticController& c) {
  RequestStatus s;
  s.id = r.id;
  s.name = r.name;
  s.value = r.value;
  s.step = c.state().step;
  return s;
}

}  // namespace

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
  RequestStatus s = status_for(r, controller);
  if (is_matrix_name(r.name)) {
    const bool is_c = r.name == "C";
    const std::size_t rows = static_cast<std::size_t>(controller.motors());
    const std::size_t cols = is_c ? static_cast<std::size_t>(controller.sensors()) : 1;
    if (r.values.size() != rows * cols) {
      s.result = RequestResult::kWrongShape;
      s.reason = r.name + " needs " + std::to_string(rows * cols) + " values (" +
                 std::to_string(rows) + " x " + std::to_string(cols) + (is_c ? ", row-major" : "") +
                 "), got " + std::to_string(r.values.size());
      return s;
    }
    for (double v : r.values) {
      if (!std::isfinite(v)) {
        s.result = RequestResult::kNotANumber;
        s.reason = r.name + " values must be finite numbers";
        return s;
      }
    }
    if (is_c) {
      Eigen::MatrixXd C(rows, cols);
      for (std::size_t i = 0; i < rows; ++i) {
        for (std::size_t j = 0; j < cols; ++j) C(i, j) = r.values[i * cols + j];
      }
      controller.set_controller_matrix(C);
    } else {
      controller.set_controller_bias(Eigen::Map<const Eigen::VectorXd>(r.values.data(), rows));
    }
    s.result = RequestResult::kApplied;
    return s;
  }
  const ParameterSpec* spec = find_parameter(r.name);
  if (spec != nullptr) {
    s.min_value = spec->min_value;
    s.max_value = spec->max_value;
  }
  const SetResult set = controller.set_parameter(r.name, r.value);
  s.result = result_of(set.outcome);
  s.reason = set.reason;
  if (set.applied()) s.value = spec->get(controller.params());
  return s;
}

RequestStatus ParameterRequests::submit(HomeokineticController& controller,
                                        const ParameterRequest& r) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  if (r.apply_at_step < 0 || r.apply_at_step == step) return apply(controller, r);
  RequestStatus s = status_for(r, controller);
  if (r.apply_at_step < step) {
    s.result = RequestResult::kStepPassed;
    s.reason = "step " + std::to_string(r.apply_at_step) + " has passed (now at step " +
               std::to_string(step) + ")";
    return s;
  }
  if (!is_matrix_name(r.name) && find_parameter(r.name) == nullptr) {
    s.result = RequestResult::kUnknownName;
    s.reason = "unknown parameter '" + r.name + "'";
    return s;
  }
  pending_.push_back(r);
  s.result = RequestResult::kScheduled;
  s.reason = "applies at step " + std::to_string(r.apply_at_step);
  return s;
}

void ParameterRequests::apply_due(HomeokineticController& controller,
                                  std::vector<RequestStatus>& statuses) {
  const auto step = static_cast<std::int64_t>(controller.state().step);
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->apply_at_step <= step) {
      statuses.push_back(apply(controller, *it));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace hk::controller
