// SPDX-License-Identifier: Apache-2.0
// libFuzzer: hk-replay's CSV row parser (SensorLogReader) on arbitrary bytes. It must either read
// rows of one length with finite values or throw SensorLogError; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "hk/controller/sensor_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  hk::controller::SensorLogReader reader(in, 128);
  Eigen::VectorXd row;
  try {
    while (reader.next(row)) {
      if (row.size() != reader.columns() || row.size() < 1 || row.size() > 128) std::abort();
      for (Eigen::Index i = 0; i < row.size(); ++i) {
        if (!std::isfinite(row(i))) std::abort();
      }
    }
  } catch (const hk::controller::SensorLogError&) {
  }
  return 0;
}
