// SPDX-License-Identifier: Apache-2.0
#pragma once
// The controller's parameters: one table (name, kind, default, bounds, description) that the
// controller, hk-replay's and hk-controller's command lines, --help and the hk/params topic all
// read. Parameters live apart from the learning state (see homeokinetic_controller.hpp).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "hk/common/fixed_text.hpp"

namespace hk::controller {

// Validated parameter values. A default-constructed ControllerParams holds the table's defaults.
struct ControllerParams {
  double eps_c;           // controller learning rate epsilon (Eq. 9, 11)
  double eps_a;           // model learning rate epsilon_A (Eq. 12)
  double damping;         // model damping beta (Eq. 12), per step
  double reg;             // Tikhonov term delta in (L L^T + delta I)^-1
  double clip_c;          // per-element bound on dC, dh per step; 0 = no clipping
  double clip_a;          // per-element bound on dA, db per step; 0 = no clipping
  double noise;           // sigma of the Gaussian noise added to the motor values
  double c_init;          // initial C = c_init * I (m x n)
  double a_init;          // initial A = a_init * I (n x m)
  double init_random;     // amplitude of uniform random entries added to initial C and A
  std::uint64_t seed;     // seed of every random draw (initialisation, noise)
  bool learn_controller;  // Eq. 11 on/off
  bool learn_model;       // Eq. 12 on/off

  ControllerParams();
};

enum class ParameterKind { kReal, kFlag, kInteger };

// When a parameter may change: kRuntime any time, kStartUp only before the first step
// (it shapes the initial state).
enum class ParameterPhase { kRuntime, kStartUp };

struct ParameterSpec {
  std::string_view name;
  ParameterKind kind;
  ParameterPhase phase;
  double default_value;
  double min_value;
  double max_value;
  std::string_view description;
  double (*get)(const ControllerParams&);
  void (*set)(ControllerParams&, double);
};

inline constexpr std::size_t kParameterCount = 13;

const std::array<ParameterSpec, kParameterCount>& parameter_table();

// nullptr when no parameter has that name.
const ParameterSpec* find_parameter(std::string_view name);

// The outcome of a parameter change, the one enum for it: set_parameter() gives the first five,
// parameter requests (parameter_requests.hpp) all of them. The daemon maps it once to the wire's
// hk::ParameterResult, and hk-param once to text.
enum class ParameterOutcome {
  kApplied,
  kUnknownName,
  kNotANumber,
  kOutOfRange,    // outside [min, max], or not 0/1 for a flag, or not whole for an integer
  kNotAtRuntime,  // a start-up parameter, changed after start-up
  kScheduled,     // a request for a later step, checked and queued
  kWrongShape,    // C or h with the wrong number of values
  kStepPassed,    // a request for a step that has already been taken
  kQueueFull,     // more pending requests than the queue holds
};

// A reason fits the wire's hk::Reason (127 characters).
using ReasonText = hk::common::FixedText<128>;

struct SetResult {
  ParameterOutcome outcome;
  ReasonText reason;  // empty when applied
  bool applied() const { return outcome == ParameterOutcome::kApplied; }
};

// Checks `value` against the table and stores it in `params` only when it is valid.
// `now` is kStartUp while the controller is being configured, kRuntime afterwards.
// Real-time safe: no allocation, also on rejection.
SetResult set_parameter(ControllerParams& params, std::string_view name, double value,
                        ParameterPhase now);

// The value of a parameter as a double (flags are 0/1). Precondition: `name` is in the table.
double get_parameter(const ControllerParams& params, std::string_view name);

// The command-line spelling of a parameter: "eps_c" -> "--eps-c".
std::string flag_name(const ParameterSpec& spec);

}  // namespace hk::controller
