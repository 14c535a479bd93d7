// SPDX-License-Identifier: Apache-2.0
// Controller step benchmark: median nanoseconds per HomeokineticController::step for several
// shapes, the step's FLOP count, the machine's dense GEMM rate with Eigen measured in the same
// run (so each step also reads as a multiple of its FLOP bound; also against the GEMM rate Eigen
// reaches at the step's own size n), and the same step written
// straightforwardly (PlainReferenceStep) as the baseline. Writes JSON to the path given.
//
//   hk_controller_bench OUT.json [--quick]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controller/plain_reference_step.hpp"
#include "controller/test_matrices.hpp"
#include "hk/controller/forward_model.hpp"
#include "hk/controller/homeokinetic_controller.hpp"
#include "time_loop_error.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Median GFLOP/s of C = A B for square matrices of the given size (2 size^3 flops each).
double gemm_gflops(int size, int repetitions) {
  std::mt19937_64 rng(1);
  const Eigen::MatrixXd A = hk::test::uniform_matrix(size, size, 1.0, rng);
  const Eigen::MatrixXd B = hk::test::uniform_matrix(size, size, 1.0, rng);
  Eigen::MatrixXd C(size, size);
  std::vector<double> rates;
  // Small products are timed in batches so that each sample lasts well above the clock's grain.
  const int per_sample = std::max(1, 2000000 / (size * size * size));
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    for (int i = 0; i < per_sample; ++i) C.noalias() = A * B;
    const double s = std::chrono::duration<double>(Clock::now() - start).count() / per_sample;
    rates.push_back(2.0 * size * size * size / s / 1e9);
  }
  if (!C.allFinite()) std::abort();
  return median(rates);
}

double step_flops(int n, int m) {
  // The updates (C += dC, A += dA, ...) are counted inside flops() and model_flops().
  return hk::controller::TimeLoopError::flops(n, m) + hk::controller::model_flops(n, m) +
         2.0 * m * n + 2.0 * m;  // z = C x + h, tanh
}

// Median ns per step over `batches` batches of `per_batch` steps each.
template <typename Step>
double ns_per_step(Step&& step, int batches, int per_batch) {
  for (int i = 0; i < per_batch; ++i) step(i);  // warm-up
  std::vector<double> samples;
  for (int b = 0; b < batches; ++b) {
    const auto start = Clock::now();
    for (int i = 0; i < per_batch; ++i) step(i);
    samples.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
                      per_batch);
  }
  return median(samples);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: hk_controller_bench OUT.json [--quick]\n"
                 "Times the homeokinetic step for n = m in {2, 3, 6, 12, 20, 50, 100} and\n"
                 "n = 6, m = 3, against the FLOP bound from a GEMM measured in the same run.\n";
    return argc < 2 ? 2 : 0;
  }
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  const int batches = quick ? 5 : 31;

  const double gflops = gemm_gflops(256, quick ? 5 : 51);
  std::printf("GEMM (Eigen, 256 x 256, one core): %.2f GFLOP/s\n", gflops);
  std::printf("%5s %5s %12s %12s %10s %10s %14s %10s\n", "n", "m", "ns/step", "flops", "x bound",
              "x bound@n", "baseline ns", "speed-up");

  nlohmann::json steps = nlohmann::json::array();
  const std::vector<std::pair<int, int>> shapes = {{2, 2},   {3, 3},   {6, 6},     {12, 12},
                                                   {20, 20}, {50, 50}, {100, 100}, {6, 3}};
  for (const auto& [n, m] : shapes) {
    auto params = hk::test::safeguarded_params();
    params.noise = 0.0;  // the straightforward baseline is noise-free
    std::mt19937_64 rng(7);
    std::vector<Eigen::VectorXd> inputs;
    for (int i = 0; i < 64; ++i) inputs.push_back(hk::test::uniform_vector(n, 0.8, rng));
    const double flops = step_flops(n, m);
    // About a millisecond of work per batch.
    const int per_batch = std::max(20, static_cast<int>(2e5 / flops));

    hk::controller::HomeokineticController controller(n, m, params);
    Eigen::VectorXd y(m);
    const double ns =
        ns_per_step([&](int i) { controller.step(inputs[static_cast<std::size_t>(i) % 64], y); },
                    batches, per_batch);

    hk::test::PlainReferenceStep plain(controller);
    Eigen::VectorXd y_plain(m);
    const double baseline = ns_per_step(
        [&](int i) { y_plain = plain.step(inputs[static_cast<std::size_t>(i) % 64], params); },
        batches, per_batch);
    if (!y.allFinite() || !y_plain.allFinite()) {
      std::cerr << "non-finite motor values at n = " << n << ", m = " << m << "\n";
      return 1;
    }

    const double bound_ns = flops / gflops;  // GFLOP/s = flops per ns
    // What Eigen's GEMM itself reaches at the step's size: how far the step is from that.
    const double gflops_at_n = gemm_gflops(n, quick ? 5 : 21);
    std::printf("%5d %5d %12.1f %12.0f %10.2f %10.2f %14.1f %10.2f\n", n, m, ns, flops,
                ns / bound_ns, ns / (flops / gflops_at_n), baseline, baseline / ns);
    steps.push_back({{"n", n},
                     {"m", m},
                     {"ns_per_step", ns},
                     {"flops", flops},
                     {"flop_bound_ns", bound_ns},
                     {"times_flop_bound", ns / bound_ns},
                     {"gemm_gflops_at_n", gflops_at_n},
                     {"times_flop_bound_at_n", ns / (flops / gflops_at_n)},
                     {"baseline_ns_per_step", baseline},
                     {"speedup_vs_baseline", baseline / ns},
                     {"steps_per_batch", per_batch},
                     {"batches", batches}});
  }
  const nlohmann::json out = {{"gemm_gflops", gflops},
                              {"gemm_size", 256},
                              {"note", "median of batches; one core; Release -O3 -march=native"},
                              {"steps", steps}};
  std::ofstream file(argv[1]);
  file << out.dump(2) << "\n";
  if (!file) {
    std::cerr << "cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}
