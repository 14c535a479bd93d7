// SPDX-License-Identifier: Apache-2.0
#pragma once
// The measured signatures of the paper's experiments (docs/design.md, "The experiments"), computed
// from the monitor's records of one robot (robot_records.hpp). Each signature is a number compared
// with a threshold; the thresholds are ours, chosen from observed runs and stated in the README,
// and each must fail when its effect is absent (e.g. with controller learning off).
//
// The measures they are built from, on plain series:
//   held_modes       stretches in which a dominant frequency stays within +-tolerance of its
//                    stretch's first value for at least min_hold seconds (a "mode", Sec. 4.3)
//   circulation      the longest stretch of a path around the origin with a near-constant radius
//                    (radius coefficient of variation below max_cv) and the turns made in it
//   block_variances  the variance of a series in consecutive blocks of samples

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

struct HeldMode {
  double start_s = 0, end_s = 0, hz = 0;
  double duration_s() const { return end_s - start_s; }
};

// t and hz of equal length, t increasing. Modes at or below floor_hz (no oscillation) are left out.
std::vector<HeldMode> held_modes(const std::vector<double>& t, const std::vector<double>& hz,
                                 double min_hold_s, double tolerance_hz, double floor_hz);

// Distinct frequencies among modes (two modes are distinct when further apart than tolerance_hz).
int distinct_frequencies(const std::vector<HeldMode>& modes, double tolerance_hz);

struct Circulation {
  double duration_s = 0;  // of the longest stretch
  double turns = 0;       // |accumulated polar angle| / 2 pi within it
  double radius_m = 0;    // mean radius within it
  double start_s = 0;
};

// Sliding windows of window_s; a window qualifies when its radius CV < max_cv and its mean radius
// > min_radius_m; the longest run of qualifying windows is reported.
Circulation circulation(const std::vector<double>& t, const std::vector<double>& px,
                        const std::vector<double>& py, double window_s, double max_cv,
                        double min_radius_m);

// Variance of v[i] for i in [k*block, (k+1)*block), k = 0, 1, ... (a last partial block is
// dropped).
std::vector<double> block_variances(const std::vector<double>& v, std::size_t block);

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
