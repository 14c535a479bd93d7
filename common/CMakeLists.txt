# SPDX-License-Identifier: Apache-2.0
# hk_common: what every daemon and library shares, without DDS: atomic files, topic names, the
# fixed-rate loop. The DDS participant set-up joins as its own target with the runtime.
add_library(hk_common STATIC
  src/atomic_file.cpp
  src/fixed_rate_loop.cpp
  src/shutdown_signal.cpp
  src/latency_histogram.cpp
  src/process_stats.cpp
  src/security_files.cpp
  src/robot_name.cpp
  src/rate_limited_log.cpp
  src/writer_pin.cpp
  src/writer_partitions.cpp
  src/config_file.cpp)
target_include_directories(hk_common PUBLIC include)

# hk_common_dds: the DDS participant from a named XML profile (deploy/profiles), topic QoS, typed
# writers and readers. Daemons link it; the math libraries do not.
add_library(hk_common_dds STATIC
  src/dds_participant.cpp
  src/fastdds_log.cpp
  src/topic_qos.cpp)
target_include_directories(hk_common_dds PUBLIC include)
target_link_libraries(hk_common_dds PUBLIC hk_common hk_idl fastrtps fastcdr)
target_compile_definitions(hk_common_dds PRIVATE
  HK_DEFAULT_PROFILES_DIR="${PROJECT_SOURCE_DIR}/deploy/profiles")
