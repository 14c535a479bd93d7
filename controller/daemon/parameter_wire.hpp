// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameter requests and their answers between the wire (idl/params.idl) and the library's types
// (hk/controller/parameter_requests.hpp): the one mapping each way, used by hk-controller and by
// the wire fuzz harness. Header-only: it needs the generated types, which hk_controller does not.

#include <cstddef>
#include "hk/controller/parameter_requests.hpp"

#include "params.h"

namespace hk::controller {

inline ParameterRequest request_from_wire(const hk::ParameterUpdate& u) {
  ParameterRequest r;
  r.action = u.action() == hk::PARAM_LIST  ? ParameterAction::kList
             : u.action() == hk::PARAM_GET ? ParameterAction::kGet
                                           : ParameterAction::kSet;
  r.id = u.request_id();
  r.name = u.name();
  r.value = u.value();
  r.values = u.values();
  r.apply_at_step = u.apply_at_step();
  return r;
}

// In the order of ParameterOutcome's values.
inline hk::ParameterResult wire_result(ParameterOutcome r) {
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
                static_cast<std::size_t>(ParameterOutcome::kQueueFull) + 1);
  return kWire[static_cast<std::size_t>(r)];
}

}  // namespace hk::controller
