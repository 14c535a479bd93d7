// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameter requests and their answers between the wire (idl/params.idl) and the library's types
// (hk/controller/parameter_requests.hpp): the one mapping each way, used by hk-controller and by
// the wire fuzz harness. Header-only: it needs the generated types, which hk_controller does not.

#include <cstddef>

#include "hk/controller/parameter_requests.hpp"
#include "params.h"

namespace hk::node {

// Fills `r` (reusing its buffers). A name longer than the wire's bound is cut to 31 characters,
// which no parameter's name is, so it is refused as unknown. "reinitialize" is the one set
// request that is not a parameter: it becomes kReinitialize.
inline void request_from_wire(const hk::ParameterUpdate& u, hk::controller::ParameterRequest& r) {
  r.action = u.action() == hk::PARAM_LIST  ? hk::controller::ParameterAction::kList
             : u.action() == hk::PARAM_GET ? hk::controller::ParameterAction::kGet
                                           : hk::controller::ParameterAction::kSet;
  r.id = u.request_id();
  r.name = u.name();
  if (r.action == hk::controller::ParameterAction::kSet && r.name == "reinitialize") {
    r.action = hk::controller::ParameterAction::kReinitialize;
  }
  r.value = u.value();
  r.values.assign(u.values().begin(), u.values().end());
  r.apply_at_step = u.apply_at_step();
}

inline hk::controller::ParameterRequest request_from_wire(const hk::ParameterUpdate& u) {
  hk::controller::ParameterRequest r;
  request_from_wire(u, r);
  return r;
}

// In the order of hk::controller::ParameterOutcome's values.
inline hk::ParameterResult wire_result(hk::controller::ParameterOutcome r) {
  constexpr hk::ParameterResult kWire[] = {hk::PARAM_APPLIED,
                                           hk::PARAM_REJECTED_UNKNOWN_NAME,
                                           hk::PARAM_REJECTED_NOT_A_NUMBER,
                                           hk::PARAM_REJECTED_OUT_OF_RANGE,
                                           hk::PARAM_REJECTED_NOT_AT_RUNTIME,
                                           hk::PARAM_SCHEDULED,
                                           hk::PARAM_REJECTED_WRONG_SHAPE,
                                           hk::PARAM_REJECTED_STEP_PASSED,
                                           hk::PARAM_REJECTED_QUEUE_FULL};
  static_assert(sizeof kWire / sizeof kWire[0] ==
                static_cast<std::size_t>(hk::controller::ParameterOutcome::kQueueFull) + 1);
  return kWire[static_cast<std::size_t>(r)];
}

}  // namespace hk::node
