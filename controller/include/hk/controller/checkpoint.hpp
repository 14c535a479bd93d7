// SPDX-License-Identifier: Apache-2.0
#pragma once
// Checkpoints of a controller as JSON: the parameters, the learnt state (C, h, A, b and the
// previous step's vectors), the step count and the random generator's state, so that a restarted
// controller continues exactly where it stopped. Written atomically (temp file + fsync + rename).
//
//   {"format": "hk-controller-checkpoint", "version": 1, "sensors": n, "motors": m,
//    "step": t, "params": {"eps_c": ..., ...}, "C": [[...], ...], "h": [...], "A": [[...], ...],
//    "b": [...], "x_prev": [...], "y_prev": [...], "y_sent_prev": [...], "random_state": "..."}
//
// Matrices are lists of rows. Numbers round-trip exactly (shortest representation that reads
// back to the same double). Nothing here is real-time safe.

#include <string>

#include <nlohmann/json.hpp>

#include "hk/controller/homeokinetic_controller.hpp"

namespace hk::controller {

// Bounds of what a checkpoint may hold (those of the wire contract, idl/bounds.idl): n, m <= 128;
// a file of at most kMaxCheckpointBytes; JSON nested at most kMaxCheckpointDepth deep.
inline constexpr int kMaxCheckpointDimension = 128;
inline constexpr std::size_t kMaxCheckpointBytes = 8u << 20;
inline constexpr int kMaxCheckpointDepth = 4;

// {"C": [[...], ...], "h": [...], "A": [[...], ...], "b": [...]}: what hk-replay's --state-out
// writes.
nlohmann::json learnt_matrices_json(const LearningState& state);

nlohmann::json checkpoint_json(const HomeokineticController& controller);

// Throws std::runtime_error with a message naming the offending field when the JSON is not a
// checkpoint of this format, has inconsistent shapes, or holds non-finite or out-of-range values.
HomeokineticController controller_from_checkpoint(const nlohmann::json& checkpoint);

void save_checkpoint(const std::string& path, const HomeokineticController& controller);

// The text of a checkpoint file as JSON. Throws std::runtime_error when it is not JSON, or is
// nested deeper than kMaxCheckpointDepth (refused while parsing, before the depth can hurt).
nlohmann::json parse_checkpoint_text(const std::string& text);

// Throws std::runtime_error naming the path when the file is missing, unreadable, larger than
// kMaxCheckpointBytes or invalid.
HomeokineticController load_checkpoint(const std::string& path);

}  // namespace hk::controller
