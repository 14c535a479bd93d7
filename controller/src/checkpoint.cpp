// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/checkpoint.hpp"

#include <cmath>
#include <stdexcept>

#include "hk/common/atomic_file.hpp"

namespace hk::controller {
namespace {

constexpr const char* kFormat = "hk-controller-checkpoint";
constexpr int kVersion = 1;

nlohmann::json matrix_json(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

const nlohmann::json& field(const nlohmann::json& j, const char* name) {
  if (!j.is_object() || !j.contains(name)) {
    throw std::runtime_error(std::string("checkpoint has no field '") + name + "'");
  }
  return j.at(name);
}

double finite_number(const nlohmann::json& j, const std::string& where) {
  if (!j.is_number()) throw std::runtime_error(where + " is not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw std::runtime_error(where + " is not finite");
  return v;
}

Eigen::VectorXd vector_from(const nlohmann::json& j, const char* name, Eigen::Index size) {
  const nlohmann::json& a = field(j, name);
  if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != size) {
    throw std::runtime_error(std::string("checkpoint field '") + name + "' must be a list of " +
                             std::to_string(size) + " numbers");
  }
  Eigen::VectorXd v(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    v(i) = finite_number(a[i], std::string(name) + "[" + std::to_string(i) + "]");
  }
  return v;
}

Eigen::MatrixXd matrix_from(const nlohmann::json& j, const char* name, Eigen::Index rows,
                            Eigen::Index cols) {
  const nlohmann::json& a = field(j, name);
  const std::string shape = std::to_string(rows) + " x " + std::to_string(cols);
  if (!a.is_array() || static_cast<Eigen::Index>(a.size()) != rows) {
    throw std::runtime_error(std::string("checkpoint field '") + name + "' must be " + shape);
  }
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    if (!a[i].is_array() || static_cast<Eigen::Index>(a[i].size()) != cols) {
      throw std::runtime_error(std::string("checkpoint field '") + name + "' must be " + shape);
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      M(i, c) = finite_number(
          a[i][c], std::string(name) + "[" + std::to_string(i) + "][" + std::to_string(c) + "]");
    }
  }
  return M;
}

int dimension(const nlohmann::json& j, const char* name) {
  const nlohmann::json& d = field(j, name);
  if (!d.is_number_integer() || d.get<long long>() < 1 ||
      d.get<long long>() > kMaxCheckpointDimension) {
    throw std::runtime_error(std::string("checkpoint field '") + name +
                             "' must be a whole number from 1 to " +
                             std::to_string(kMaxCheckpointDimension));
  }
  return d.get<int>();
}

}  // namespace

nlohmann::json learnt_matrices_json(const LearningState& state) {
  return {{"C", matrix_json(state.C)},
          {"h", vector_json(state.h)},
          {"A", matrix_json(state.A)},
          {"b", vector_json(state.b)}};
}

nlohmann::json checkpoint_json(const HomeokineticController& controller) {
  const LearningState& s = controller.state();
  nlohmann::json params = nlohmann::json::object();
  for (const auto& spec : parameter_table()) {
    params[std::string(spec.name)] = spec.get(controller.params());
  }
  nlohmann::json j = learnt_matrices_json(s);
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["sensors"] = controller.sensors();
  j["motors"] = controller.motors();
  j["step"] = s.step;
  j["params"] = std::move(params);
  j["x_prev"] = vector_json(s.x_prev);
  j["y_prev"] = vector_json(s.y_prev);
  j["y_sent_prev"] = vector_json(s.y_sent_prev);
  j["random_state"] = controller.random_state();
  return j;
}

namespace {

HomeokineticController controller_from_fields(const nlohmann::json& j) {
  // Not j.value("format", ""): it throws a type_error when "format" is not text (found by
  // checkpoint_fuzz, kept as corpus/checkpoint/crash-format-array).
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || format == j.end() || !format->is_string() ||
      format->get_ref<const std::string&>() != kFormat) {
    throw std::runtime_error(std::string("not a controller checkpoint (\"format\" is not \"") +
                             kFormat + "\")");
  }
  if (field(j, "version") != kVersion) {
    throw std::runtime_error("checkpoint version " + field(j, "version").dump() +
                             " is not supported (this build reads version " +
                             std::to_string(kVersion) + ")");
  }
  const int n = dimension(j, "sensors");
  const int m = dimension(j, "motors");
  ControllerParams params;
  const nlohmann::json& stored = field(j, "params");
  if (!stored.is_object()) throw std::runtime_error("checkpoint field 'params' must be an object");
  for (const auto& [name, value] : stored.items()) {
    const double v = finite_number(value, "params." + name);
    const SetResult result = set_parameter(params, name, v, ParameterPhase::kStartUp);
    if (!result.applied()) throw std::runtime_error("checkpoint params: " + result.reason.str());
  }
  const nlohmann::json& step = field(j, "step");
  if (!step.is_number_unsigned() && !(step.is_number_integer() && step.get<long long>() >= 0)) {
    throw std::runtime_error("checkpoint field 'step' must be a whole number >= 0");
  }
  LearningState state;
  state.C = matrix_from(j, "C", m, n);
  state.h = vector_from(j, "h", m);
  state.A = matrix_from(j, "A", n, m);
  state.b = vector_from(j, "b", n);
  state.x_prev = vector_from(j, "x_prev", n);
  state.y_prev = vector_from(j, "y_prev", m);
  state.y_sent_prev = vector_from(j, "y_sent_prev", m);
  state.step = step.get<std::uint64_t>();

  HomeokineticController controller(n, m, params);
  controller.restore(state);
  const nlohmann::json& random = field(j, "random_state");
  if (!random.is_string()) throw std::runtime_error("checkpoint field 'random_state' must be text");
  try {
    controller.set_random_state(random.get<std::string>());
  } catch (const std::invalid_argument&) {
    throw std::runtime_error("checkpoint field 'random_state' is not a generator state");
  }
  return controller;
}

}  // namespace

HomeokineticController controller_from_checkpoint(const nlohmann::json& j) {
  // Every field is checked for its type first; a JSON exception that still escapes is a field
  // of the wrong type all the same, and is reported as a refusal, not thrown past the caller.
  try {
    return controller_from_fields(j);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("a field of the wrong type: ") + e.what());
  }
}

void save_checkpoint(const std::string& path, const HomeokineticController& controller) {
  common::write_file_atomically(path, checkpoint_json(controller).dump(1) + "\n");
}

nlohmann::json parse_checkpoint_text(const std::string& text) {
  const nlohmann::json::parser_callback_t depth_limit = [](int depth, nlohmann::json::parse_event_t,
                                                           nlohmann::json&) {
    if (depth > kMaxCheckpointDepth) {
      throw std::runtime_error("JSON nested deeper than " + std::to_string(kMaxCheckpointDepth) +
                               " levels");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, depth_limit);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not valid JSON: ") + e.what());
  }
}

HomeokineticController load_checkpoint(const std::string& path) {
  nlohmann::json j;
  try {
    j = parse_checkpoint_text(common::read_file(path, kMaxCheckpointBytes));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("checkpoint '" + path + "': " + e.what());
  }
  try {
    return controller_from_checkpoint(j);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("checkpoint '" + path + "': " + e.what());
  }
}

}  // namespace hk::controller
