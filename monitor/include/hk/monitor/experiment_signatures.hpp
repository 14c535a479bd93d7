// SPDX-License-Identifier: Apache-2.0
#pragma once
// The measured signatures of the paper's experiments (docs/design.md, "The experiments"), computed
// from the monitor's records of one robot (robot_records.hpp) with the measures of body_motion.hpp,
// circulation_laps.hpp and frequency_episodes.hpp. Each signature is a number compared with a
// threshold; the thresholds are ours, set from the distributions over seeds with learning on and
// off (deploy/experiment.sh --seeds, README), and each must fail when its mechanism is absent.

#include <string>
#include <vector>

namespace hk::monitor {

struct Signature {
  std::string name;
  double value = 0.0;
  double threshold = 0.0;
  bool above = true;  // holds when value > threshold (else when value < threshold)
  std::string meaning;
  bool holds() const { return above ? value > threshold : value < threshold; }
};

struct SignatureOptions {
  double switch_step = 4550;  // wheeled-deprivation: where controller learning is switched on
};

// The signatures of experiment `id` from the records in `dir`. Throws std::runtime_error for an
// unknown id or missing/short records.
std::vector<Signature> experiment_signatures(const std::string& id, const std::string& dir,
                                             const SignatureOptions& options);

// The ids experiment_signatures() knows.
std::vector<std::string> experiment_ids();

}  // namespace hk::monitor
