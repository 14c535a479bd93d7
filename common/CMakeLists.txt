# hk_common: what every daemon and library shares, without DDS: atomic files, topic names, the
# fixed-rate loop. The DDS participant set-up joins as its own target with the runtime.
add_library(hk_common STATIC
  src/atomic_file.cpp
  src/fixed_rate_loop.cpp
  src/wakeup_latency_histogram.cpp)
target_include_directories(hk_common PUBLIC include)
