# SPDX-License-Identifier: Apache-2.0
# hk_common: what every daemon and library shares, without DDS: atomic files, topic names, the
# fixed-rate loop, bounded hand-off queues, fixed-size text.
add_library(hk_common STATIC
  src/atomic_file.cpp
  src/fixed_rate_loop.cpp
  src/shutdown_signal.cpp
  src/latency_histogram.cpp
  src/process_stats.cpp
  src/security_files.cpp
  src/robot_name.cpp
  src/robot_roster.cpp
  src/rate_limited_log.cpp
  src/library_log.cpp
  src/writer_pin.cpp
  src/tick_phase.cpp
  src/writer_partitions.cpp
  src/writer_quota.cpp
  src/config_file.cpp)
target_include_directories(hk_common PUBLIC include)

# hk_common_daemon: what the daemons share, with DDS (common/daemon/include, a separate include
# folder, so that a library linking only hk_common cannot include a DDS header): the participant
# from a named XML profile (deploy/profiles), topic QoS, typed and pinned readers and writers,
# health, logs (spdlog) and the telemetry thread that takes them off the real-time thread.
find_package(spdlog REQUIRED)
add_library(hk_common_daemon STATIC
  daemon/src/dds_participant.cpp
  daemon/src/fastdds_log.cpp
  daemon/src/topic_qos.cpp
  daemon/src/daemon_log.cpp
  daemon/src/daemon_telemetry.cpp
  daemon/src/health_publisher.cpp
  daemon/src/daemon_wait_set.cpp)
target_include_directories(hk_common_daemon PUBLIC daemon/include)
target_link_libraries(hk_common_daemon PUBLIC hk_common hk_idl fastrtps fastcdr spdlog::spdlog
  CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(hk_common_daemon PRIVATE
  HK_DEFAULT_PROFILES_DIR="${PROJECT_SOURCE_DIR}/deploy/profiles")
