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

// {"C": [[...], ...], "h": [...], "A": [[...], ...], "b": [...]}: what hk-replay's --state-out
// writes.
nlohmann::json learnt_matrices_json(const LearningState& state);

nlohmann::json checkpoint_json(const HomeokineticController& controller);

// Throws std::runtime_error with a message naming the offending field when the JSON is not a
// checkpoint of this format, has inconsistent shapes, or holds non-finite or out-of-range values.
HomeokineticController controller_from_checkpoint(const nlohmann::json& checkpoint);

void save_checkpoint(const std::string& path, const HomeokineticController& controller);

// Throws std::runtime_error naming the path when the file is missing, unreadable or invalid.
HomeokineticController load_checkpoint(const std::string& path);

}  // namespace hk::controller
