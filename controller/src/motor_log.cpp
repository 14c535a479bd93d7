// SPDX-License-Identifier: Apache-2.0
#include "hk/controller/motor_log.hpp"

namespace hk::controller {

void write_motor_log_header(std::FILE* out, int motors) {
  std::fputs("step", out);
  for (int i = 0; i < motors; ++i) std::fprintf(out, ",y%d", i);
  std::fputs(",E\n", out);
}

void write_motor_log_row(std::FILE* out, std::uint64_t step, const double* y, int motors,
                         double E) {
  std::fprintf(out, "%llu", static_cast<unsigned long long>(step));
  for (int i = 0; i < motors; ++i) std::fprintf(out, ",%.17g", y[i]);
  std::fprintf(out, ",%.17g\n", E);
}

}  // namespace hk::controller
