// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/parameter_table.hpp"

#include <cmath>
#include <cstdio>

namespace hk::controller {
namespace {

using K = ParameterKind;
using P = ParameterPhase;

// 2^53: the largest integer a double (the wire type of every parameter) holds exactly.
constexpr double kMaxExactInteger = 9007199254740992.0;

const std::array<ParameterSpec, kParameterCount> kTable = {{
    {"eps_c", K::kReal, P::kRuntime, 0.1, 0.0, 10.0,
     "controller learning rate (Eq. 11); 0 freezes C and h",
     [](const ControllerParams& p) { return p.eps_c; },
     [](ControllerParams& p, double v) { p.eps_c = v; }},
    {"eps_a", K::kReal, P::kRuntime, 0.1, 0.0, 10.0,
     "forward-model learning rate (Eq. 12); 0 freezes A and b",
     [](const ControllerParams& p) { return p.eps_a; },
     [](ControllerParams& p, double v) { p.eps_a = v; }},
    {"damping", K::kReal, P::kRuntime, 0.0, 0.0, 1.0,
     "model damping beta per step: dA -= beta A, db -= beta b (Eq. 12)",
     [](const ControllerParams& p) { return p.damping; },
     [](ControllerParams& p, double v) { p.damping = v; }},
    {"reg", K::kReal, P::kRuntime, 0.0, 0.0, 1000.0,
     "Tikhonov term delta in (L L^T + delta I)^-1; > 0 when n > m",
     [](const ControllerParams& p) { return p.reg; },
     [](ControllerParams& p, double v) { p.reg = v; }},
    {"clip_c", K::kReal, P::kRuntime, 0.0, 0.0, 1e6,
     "bound on each element of dC and dh per step; 0 = no clipping",
     [](const ControllerParams& p) { return p.clip_c; },
     [](ControllerParams& p, double v) { p.clip_c = v; }},
    {"clip_a", K::kReal, P::kRuntime, 0.0, 0.0, 1e6,
     "bound on each element of dA and db per step; 0 = no clipping",
     [](const ControllerParams& p) { return p.clip_a; },
     [](ControllerParams& p, double v) { p.clip_a = v; }},
    {"noise", K::kReal, P::kRuntime, 0.0, 0.0, 10.0,
     "standard deviation of Gaussian noise added to the motor values (then clamped to [-1, 1])",
     [](const ControllerParams& p) { return p.noise; },
     [](ControllerParams& p, double v) { p.noise = v; }},
    {"c_init", K::kReal, P::kStartUp, 1.0, -100.0, 100.0,
     "initial controller matrix C = c_init * I", [](const ControllerParams& p) { return p.c_init; },
     [](ControllerParams& p, double v) { p.c_init = v; }},
    {"a_init", K::kReal, P::kStartUp, 1.0, -100.0, 100.0, "initial model matrix A = a_init * I",
     [](const ControllerParams& p) { return p.a_init; },
     [](ControllerParams& p, double v) { p.a_init = v; }},
    {"init_random", K::kReal, P::kStartUp, 0.0, 0.0, 10.0,
     "amplitude of uniform random entries U(-a, a) added to the initial C and A",
     [](const ControllerParams& p) { return p.init_random; },
     [](ControllerParams& p, double v) { p.init_random = v; }},
    {"seed", K::kInteger, P::kStartUp, 1.0, 0.0, kMaxExactInteger,
     "seed of every random draw (initial matrices, motor noise)",
     [](const ControllerParams& p) { return static_cast<double>(p.seed); },
     [](ControllerParams& p, double v) { p.seed = static_cast<std::uint64_t>(v); }},
    {"learn_controller", K::kFlag, P::kRuntime, 1.0, 0.0, 1.0,
     "1: learn C and h (Eq. 11); 0: hold them",
     [](const ControllerParams& p) { return p.learn_controller ? 1.0 : 0.0; },
     [](ControllerParams& p, double v) { p.learn_controller = v != 0.0; }},
    {"learn_model", K::kFlag, P::kRuntime, 1.0, 0.0, 1.0, "1: learn A and b (Eq. 12); 0: hold them",
     [](const ControllerParams& p) { return p.learn_model ? 1.0 : 0.0; },
     [](ControllerParams& p, double v) { p.learn_model = v != 0.0; }},
}};

}  // namespace

ControllerParams::ControllerParams() {
  for (const auto& spec : kTable) spec.set(*this, spec.default_value);
}

const std::array<ParameterSpec, kParameterCount>& parameter_table() { return kTable; }

const ParameterSpec* find_parameter(std::string_view name) {
  for (const auto& spec : kTable) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

SetResult set_parameter(ControllerParams& params, std::string_view name, double value,
                        ParameterPhase now) {
  const ParameterSpec* spec = find_parameter(name);
  const int length = static_cast<int>(name.size() < 64 ? name.size() : 64);
  SetResult r{ParameterOutcome::kApplied, {}};
  if (spec == nullptr) {
    r.outcome = ParameterOutcome::kUnknownName;
    r.reason.format("unknown parameter '%.*s'", length, name.data());
  } else if (!std::isfinite(value)) {
    r.outcome = ParameterOutcome::kNotANumber;
    r.reason.format("'%.*s' must be a finite number, not %.17g", length, name.data(), value);
  } else if (spec->phase == ParameterPhase::kStartUp && now == ParameterPhase::kRuntime) {
    r.outcome = ParameterOutcome::kNotAtRuntime;
    r.reason.format("'%.*s' shapes the initial state and is set only at start-up", length,
                    name.data());
  } else if (value < spec->min_value || value > spec->max_value) {
    r.outcome = ParameterOutcome::kOutOfRange;
    r.reason.format("'%.*s' = %.17g is outside [%.17g, %.17g]", length, name.data(), value,
                    spec->min_value, spec->max_value);
  } else if (spec->kind == ParameterKind::kFlag && value != 0.0 && value != 1.0) {
    r.outcome = ParameterOutcome::kOutOfRange;
    r.reason.format("'%.*s' is a flag: 0 or 1, not %.17g", length, name.data(), value);
  } else if (spec->kind == ParameterKind::kInteger && value != std::floor(value)) {
    r.outcome = ParameterOutcome::kOutOfRange;
    r.reason.format("'%.*s' is a whole number, not %.17g", length, name.data(), value);
  } else {
    spec->set(params, value);
  }
  return r;
}

double get_parameter(const ControllerParams& params, std::string_view name) {
  return find_parameter(name)->get(params);
}

std::string flag_name(const ParameterSpec& spec) {
  std::string flag = "--" + std::string(spec.name);
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

}  // namespace hk::controller
