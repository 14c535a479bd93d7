// SPDX-License-Identifier: Apache-2.0
#pragma once
// The measured signatures of the paper's experiments (docs/design.md, "The experiments"), computed
// from the monitor's records of one robot (robot_records.hpp) with the measures of body_motion.hpp,
// circulation_laps.hpp and frequency_episodes.hpp. Each signature is a number compared with a
// threshold; the thresholds are ours, set from the distributions over seeds with learning on and
// off (deploy/experiment.sh --seeds, README), and each must fail when its mechanism is absent.

#include <cstdint>
#include <string>
#include <vector>

#include "hk/monitor/joint_modes.hpp"

namespace hk::monitor {

struct Signature {
  std::string name;
  double value = 0.0;
  double threshold = 0.0;
  bool above = true;  // holds when value > threshold (else when value < threshold)
  std::string meaning;
  bool holds() const { return above ? value > threshold : value < threshold; }
};

// A number reported beside the signatures, with no threshold of ours (summary.json "measures",
// seeds.json's distributions over seeds, learning on and off): what the issue or the paper states
// where no threshold decides, or where a threshold would be chosen to fit.
struct Measure {
  std::string name;
  double value = 0.0;
  std::string meaning;
};

struct SignatureOptions {
  double switch_step = 4550;  // wheeled-deprivation: where controller learning is switched on
  // sphere-axis-basin, the frozen-C control (Sec. 4.4): a run whose controller learning was
  // switched off at the start of a circulation episode of the same seed's run. det A is then
  // measured over that episode's times [start, end] (s), not over the episodes found in this run.
  double frozen_episode_start_s = -1;  // < 0: not such a run
  double frozen_episode_end_s = -1;
  int joint_axes = 1;  // snake-collective-modes: axes per joint (the plant's --snake-axes)
};

// A snake's joint angles (sensors.csv) and their held modes (joint_modes.hpp, neighbours `axes`
// apart). `held`: the modes of 30 s or more that oscillate (a quarter or more of the joints'
// power between 0.4 and 5 Hz; a slowly drifting posture does not); `waves`: those of them whose
// neighbours keep their lag (median locking 0.7 or more); `longest_wave` the longest of these,
// -1 when none. What snake-collective-modes measures, and its figure draws.
struct SnakeModes {
  std::vector<double> t;
  Eigen::MatrixXd x;
  std::vector<JointMode> modes;
  std::vector<std::size_t> held, waves;
  int longest_wave = -1;
};
SnakeModes snake_modes(const std::string& dir, int axes);

// A snake's reported measures (Measure) from its modes: the first two components' share in the
// wave modes, beside its chance level; the share of the joints' power near the modes' dominant
// frequency (JointMode::peak_share), in wave and in held modes; the first two components' share
// over the whole run.
std::vector<Measure> snake_measures(const SnakeModes& s);

// A circulation episode of a basin run, for summary.json ("episodes"): what the frozen-C control
// reruns. start_seq: the seq of the first frame at or after start_s (the controller's step there
// in lockstep); fall and recovery: det_a_through()'s for this episode alone; recovery_window:
// state.csv goes on for 30 s after it (else recovery is 0).
struct EpisodeSpan {
  double start_s = 0, end_s = 0;
  int laps = 0;
  bool recovery_window = false;
  std::uint64_t start_seq = 0;
  double fall = 0, recovery = 0;
  // Reported, no threshold: how fixed in the body the sphere's axis of rotation is through the
  // episode (axis_fixity() of body_motion.hpp, samples turning faster than 1 rad/s).
  double axis_fixity = 0;
};
// The signatures of experiment `id` from the records in `dir`; for sphere-axis-basin also the
// circulation episodes found, into `episodes` when given; for the snakes their reported measures
// (snake_measures()), into `measures` when given. Throws std::runtime_error for an
// unknown id or missing/short records.
std::vector<Signature> experiment_signatures(const std::string& id, const std::string& dir,
                                             const SignatureOptions& options,
                                             std::vector<EpisodeSpan>* episodes = nullptr,
                                             std::vector<Measure>* measures = nullptr);

// The ids experiment_signatures() knows.
std::vector<std::string> experiment_ids();
// The snakes at 10 and at 20 joints: the same claim, the same signatures and figure.
bool is_snake_experiment(const std::string& id);

}  // namespace hk::monitor
