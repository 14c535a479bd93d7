# hk_common: what every daemon and library shares. Pure C++ so far (files, topic names);
# the DDS participant set-up and the fixed-rate loop join it with the runtime.
add_library(hk_common STATIC
  src/atomic_file.cpp)
target_include_directories(hk_common PUBLIC include)
