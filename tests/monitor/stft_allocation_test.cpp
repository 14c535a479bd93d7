// SPDX-License-Identifier: Apache-2.0
// Feeding samples to the short-time Fourier transform allocates nothing after construction
// (counted by common/counting_allocator.cpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "common/counting_allocator.hpp"
#include "hk/monitor/short_time_fourier.hpp"

TEST_CASE("StftPushDoesNotAllocate", "[allocation][monitor]") {
  const long before_construction = hk::test::heap_allocations();
  hk::monitor::ShortTimeFourier stft(50.0, 10.0, 0.5);
  CHECK(hk::test::heap_allocations() > before_construction);  // the counters see the buffers
  int spectra = 0;
  const long before = hk::test::heap_allocations();
  for (int i = 0; i < 5000; ++i) spectra += stft.push(std::sin(0.37 * i)) ? 1 : 0;
  CHECK(hk::test::heap_allocations() - before == 0);
  CHECK(spectra > 100);
}
