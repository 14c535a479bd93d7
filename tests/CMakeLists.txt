# SPDX-License-Identifier: Apache-2.0
# Tests. Labels: "unit" (in-process Catch2; also run under ASan + UBSan), "cli" (real
# executables on real files). Benchmarks (bench/) are built here and run by deploy/bench.sh.

set(HK_TEST_PROPERTIES LABELS unit)

add_executable(hk_unit_tests
  common/atomic_file_test.cpp
  common/fixed_rate_loop_test.cpp
  common/security_files_test.cpp
  common/robot_name_test.cpp
  common/robot_roster_test.cpp
  common/rate_limited_log_test.cpp
  common/library_log_test.cpp
  common/writer_quota_test.cpp
  common/writer_pin_test.cpp
  common/tick_phase_test.cpp
  common/writer_partitions_test.cpp
  common/config_file_test.cpp
  common/finite_validators_test.cpp
  common/handoff_queue_test.cpp
  common/reader_gate_test.cpp
  controller/parameter_table_test.cpp
  controller/padded_linear_algebra_test.cpp
  controller/motor_tanh_test.cpp
  controller/clipped_updates_test.cpp
  controller/matrix_vector_test.cpp
  controller/time_loop_error_test.cpp
  controller/forward_model_test.cpp
  controller/homeokinetic_controller_test.cpp
  controller/paper_scenarios_test.cpp
  controller/checkpoint_test.cpp
  controller/sensor_log_test.cpp
  controller/parameter_requests_test.cpp
  controller/sensor_frame_check_test.cpp
  controller/frame_session_test.cpp)
# White-box: the controller's private kernels and stages (controller/src) are tested directly.
target_include_directories(hk_unit_tests PRIVATE . ${PROJECT_SOURCE_DIR}/controller/src)
target_link_libraries(hk_unit_tests PRIVATE hk_controller hk_common CLI11::CLI11 Catch2::Catch2WithMain
  Threads::Threads)
catch_discover_tests(hk_unit_tests PROPERTIES LABELS unit)

add_executable(hk_plant_tests
  plant/wheeled_robot_test.cpp
  plant/sphere_robot_test.cpp
  plant/infrared_and_basin_test.cpp
  plant/plant_test.cpp
  plant/paraboloid_basin_test.cpp
  plant/motor_watchdog_test.cpp
  plant/plant_behaviour_test.cpp
  plant/snake_robot_test.cpp)
target_link_libraries(hk_plant_tests PRIVATE hk_plant Catch2::Catch2WithMain)
catch_discover_tests(hk_plant_tests PROPERTIES LABELS unit)

add_executable(hk_monitor_tests
  monitor/short_time_fourier_test.cpp
  monitor/model_matrix_analysis_test.cpp
  monitor/robot_analysis_test.cpp
  monitor/sample_admission_test.cpp
  monitor/record_table_test.cpp
  monitor/robot_records_test.cpp
  monitor/basin_figure_test.cpp
  monitor/experiment_signatures_test.cpp
  monitor/body_motion_test.cpp
  monitor/circulation_laps_test.cpp
  monitor/frequency_episodes_test.cpp
  monitor/joint_modes_test.cpp
  monitor/snake_figure_test.cpp)
target_link_libraries(hk_monitor_tests PRIVATE hk_monitor Catch2::Catch2WithMain)
catch_discover_tests(hk_monitor_tests PROPERTIES LABELS unit)

add_executable(hk_dashboard_tests dashboard/live_robot_test.cpp dashboard/listen_address_test.cpp
  dashboard/dashboard_command_test.cpp dashboard/foxglove_protocol_test.cpp
  dashboard/wire_schemas_test.cpp dashboard/foxglove_scene_test.cpp)
target_link_libraries(hk_dashboard_tests PRIVATE hk_dashboard nlohmann_json::nlohmann_json
  Catch2::Catch2WithMain)
catch_discover_tests(hk_dashboard_tests PROPERTIES LABELS unit)

add_executable(hk_wire_tests idl/wire_roundtrip_test.cpp idl/parameter_wire_test.cpp
  idl/parameter_commands_test.cpp)
target_link_libraries(hk_wire_tests PRIVATE hk_controller_node Catch2::Catch2WithMain)
catch_discover_tests(hk_wire_tests PROPERTIES LABELS unit)

# Hot paths must not allocate: these binaries count every allocation (operator new replaced,
# malloc & co. wrapped at link time for their statically linked objects).
function(hk_add_counted_executable name source library)
  add_executable(${name} ${source} common/counting_allocator.cpp)
  target_include_directories(${name} PRIVATE .)
  target_link_libraries(${name} PRIVATE ${library} Catch2::Catch2WithMain)
  target_link_options(${name} PRIVATE
    -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=aligned_alloc
    -Wl,--wrap=posix_memalign)
endfunction()
function(hk_add_allocation_test name source library)
  hk_add_counted_executable(${name} ${source} ${library})
  catch_discover_tests(${name} PROPERTIES LABELS unit)
endfunction()
hk_add_allocation_test(hk_step_allocation_test controller/step_allocation_test.cpp hk_controller)
target_link_libraries(hk_step_allocation_test PRIVATE Threads::Threads)
hk_add_allocation_test(hk_plant_step_allocation_test plant/plant_step_allocation_test.cpp hk_plant)
hk_add_allocation_test(hk_stft_allocation_test monitor/stft_allocation_test.cpp hk_monitor)

# hk-replay as users run it: golden output, every bad-input case, and an independent NumPy
# implementation of the reference step on random inputs.
find_program(HK_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
# --version on every binary (the wire version read from idl/bounds.idl, so the two cannot drift).
file(STRINGS ${PROJECT_SOURCE_DIR}/idl/bounds.idl HK_WIRE_LINE REGEX "WIRE_VERSION_CURRENT = ")
string(REGEX REPLACE ".*= ([0-9]+).*" "\\1" HK_WIRE_VERSION "${HK_WIRE_LINE}")
add_test(NAME cli.version
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/version_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_VERSION} ${HK_WIRE_VERSION})
set_tests_properties(cli.version PROPERTIES LABELS cli TIMEOUT 60)
add_test(NAME cli.log_format
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/log_format_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(cli.log_format PROPERTIES LABELS cli TIMEOUT 120)
add_test(NAME replay.cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay_cli_test.sh $<TARGET_FILE:hk-replay>
          ${CMAKE_CURRENT_SOURCE_DIR}/replay)
add_test(NAME replay.matches_independent_reference
  COMMAND ${HK_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay/independent_reference.py
          $<TARGET_FILE:hk-replay>)
set_tests_properties(replay.cli replay.matches_independent_reference PROPERTIES
  LABELS cli TIMEOUT 300)

add_subdirectory(bench)
if(HK_FUZZ)
  add_subdirectory(fuzz)
endif()
add_executable(hk_fuzz_make_wire_seeds fuzz/make_wire_seeds.cpp)
target_link_libraries(hk_fuzz_make_wire_seeds PRIVATE hk_idl)

# Daemons as real processes over real DDS on loopback.
add_executable(hk_test_motor_responder integration/motor_responder.cpp)
target_link_libraries(hk_test_motor_responder PRIVATE hk_common_daemon CLI11::CLI11)
add_test(NAME integration.plant_daemon
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/plant_daemon_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk_test_motor_responder>)
# The integration tests compare /dev/shm before and after their daemons: one at a time.
set_tests_properties(integration.plant_daemon PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
add_executable(hk_test_frame_injector integration/frame_injector.cpp)
target_link_libraries(hk_test_frame_injector PRIVATE hk_common_daemon CLI11::CLI11)
add_test(NAME integration.controller_daemon
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/controller_daemon_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-replay>
          $<TARGET_FILE:hk-param> $<TARGET_FILE:hk_test_frame_injector>)
set_tests_properties(integration.controller_daemon PROPERTIES LABELS integration TIMEOUT 600
  RESOURCE_LOCK dds_shared_memory)

# The hostile-peer suite: an adversary on the domain attacks a running robot (issue 12).
add_executable(hk_test_adversary integration/adversary.cpp)
target_link_libraries(hk_test_adversary PRIVATE hk_common_daemon CLI11::CLI11)
foreach(profile default secure)
  add_test(NAME integration.hostile_peer_${profile}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/hostile_peer_test.sh
            $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-monitor>
            $<TARGET_FILE:hk_test_adversary> ${profile})
  set_tests_properties(integration.hostile_peer_${profile} PROPERTIES LABELS integration
    TIMEOUT 300 RESOURCE_LOCK dds_shared_memory)
endforeach()

# Every in-process test binary (label "unit"), for the sanitizer build of deploy/test.sh.
add_custom_target(hk_unit_test_binaries DEPENDS
  hk_unit_tests hk_wire_tests hk_plant_tests hk_monitor_tests hk_dashboard_tests
  hk_step_allocation_test hk_plant_step_allocation_test hk_stft_allocation_test)

add_executable(hk_test_report_tap integration/report_tap.cpp)
target_link_libraries(hk_test_report_tap PRIVATE hk_common_daemon CLI11::CLI11)
add_test(NAME integration.monitor_daemon
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/monitor_daemon_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-monitor>
          $<TARGET_FILE:hk_test_report_tap>)
set_tests_properties(integration.monitor_daemon PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
# The dashboard in headless Chromium (Debian's chromium; puppeteer-core and uPlot from npm,
# installed by deploy/install-deps.sh into dashboard/web/node_modules).
add_test(NAME integration.dashboard
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/dashboard_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-monitor>
          ${PROJECT_SOURCE_DIR}/dashboard/web/node_modules)
set_tests_properties(integration.dashboard PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
# hk-monitor as a Foxglove server, read by @foxglove/ws-protocol and decoded by Foxglove's own
# CDR/IDL decoder (npm, dashboard/web/node_modules).
add_test(NAME integration.foxglove
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/foxglove_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-monitor>
          ${PROJECT_SOURCE_DIR}/dashboard/web/node_modules $<TARGET_FILE:hk_test_adversary>)
set_tests_properties(integration.foxglove PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
add_test(NAME integration.experiments
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/experiments_test.sh ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR} ${HK_DEBIAN_PYTHON})
set_tests_properties(integration.experiments PROPERTIES LABELS integration TIMEOUT 900
  RESOURCE_LOCK dds_shared_memory)
add_test(NAME integration.experiment_identity
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/experiment_identity_test.sh
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${HK_DEBIAN_PYTHON})
set_tests_properties(integration.experiment_identity PROPERTIES LABELS integration TIMEOUT 900
  RESOURCE_LOCK dds_shared_memory)
add_test(NAME integration.discovery_server
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/discovery_server_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> ${PROJECT_SOURCE_DIR}/deploy/profiles)
set_tests_properties(integration.discovery_server PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
# Across hosts: plant, controller and monitor in network namespaces of their own, UDP only, with
# multicast discovery and with a discovery server; the plant's link is cut and restored. Needs root.
add_test(NAME integration.multihost
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/multihost_test.sh
          $<TARGET_FILE:hk-plant> $<TARGET_FILE:hk-controller> $<TARGET_FILE:hk-monitor>
          ${PROJECT_SOURCE_DIR}/deploy/profiles ${CMAKE_CURRENT_BINARY_DIR}/multihost)
set_tests_properties(integration.multihost PROPERTIES LABELS integration TIMEOUT 300
  SKIP_RETURN_CODE 77 RESOURCE_LOCK dds_shared_memory)
# DDS Security: make-security.sh's files, the secure profile end to end, intruders without
# certificates or permissions, and a capture of the loopback traffic with no plaintext in it.
add_test(NAME integration.security
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/security_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.security PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
# Per-robot authorisation: partitions per robot, grants by partition (make-security.sh --robots).
add_test(NAME integration.robot_permissions
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/robot_permissions_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(integration.robot_permissions PROPERTIES LABELS integration TIMEOUT 180
  RESOURCE_LOCK dds_shared_memory)
add_test(NAME deploy.systemd_units
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/systemd_units_test.sh
          ${PROJECT_SOURCE_DIR}/deploy/systemd ${PROJECT_BINARY_DIR})
set_tests_properties(deploy.systemd_units PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
# The soak test in short: one minute at 100 Hz realtime, the plant and then the controller killed
# and restarted every 20 s (deploy/soak.sh; the full run is `deploy/soak.sh --minutes 10`).
add_test(NAME integration.soak_short
  COMMAND ${CMAKE_COMMAND} -E env HK_BIN=${PROJECT_BINARY_DIR}
          bash ${PROJECT_SOURCE_DIR}/deploy/soak.sh --seconds 60 --churn 20 --no-build
          --out ${CMAKE_CURRENT_BINARY_DIR}/soak-short)
set_tests_properties(integration.soak_short PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)

# Interop with another DDS implementation: a Cyclone DDS client (C API, types generated by Cyclone's
# idlc from idl/) taps the running daemons and sets a parameter. Built when Debian's cyclonedds-dev
# and cyclonedds-tools are installed (deploy/install-deps.sh installs them).
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  enable_language(C)
  idlc_generate(TARGET hk_cyclone_types
    FILES ${PROJECT_SOURCE_DIR}/idl/bounds.idl ${PROJECT_SOURCE_DIR}/idl/loop.idl
          ${PROJECT_SOURCE_DIR}/idl/state.idl ${PROJECT_SOURCE_DIR}/idl/params.idl
          ${PROJECT_SOURCE_DIR}/idl/observation.idl
    INCLUDES ${PROJECT_SOURCE_DIR}/idl)
  add_executable(hk_test_cyclone_tap interop/cyclone_tap.cpp)
  target_link_libraries(hk_test_cyclone_tap PRIVATE hk_cyclone_types CycloneDDS::ddsc CLI11::CLI11)
  add_test(NAME integration.cyclone_interop
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/cyclone_interop_test.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/cyclone-interop)
  set_tests_properties(integration.cyclone_interop PROPERTIES LABELS integration TIMEOUT 300
    RESOURCE_LOCK dds_shared_memory)
else()
  message(WARNING "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the interop test is not built")
endif()

# The controller node's real-time thread, over real DDS in one process, under the counting
# allocator (issue 13). Not a unit test: it starts two participants on loopback.
hk_add_counted_executable(hk_node_allocation_test node/controller_node_allocation_test.cpp
  hk_controller_node)
add_test(NAME integration.controller_node_allocation COMMAND hk_node_allocation_test)
set_tests_properties(integration.controller_node_allocation PROPERTIES LABELS integration
  TIMEOUT 120 RESOURCE_LOCK dds_shared_memory)

# A fleet's loop topics over real DDS in one process (issue 16): one writer and one reader for
# many robots, their isolation, and the instance bounds of topic_qos.hpp.
add_executable(hk_fleet_reader_test node/fleet_reader_test.cpp)
target_link_libraries(hk_fleet_reader_test PRIVATE hk_common_daemon Catch2::Catch2WithMain)
add_test(NAME integration.fleet_reader COMMAND hk_fleet_reader_test)
set_tests_properties(integration.fleet_reader PROPERTIES LABELS integration TIMEOUT 180
  RESOURCE_LOCK dds_shared_memory)
# A fleet controller's one telemetry thread (issue 16): its threads do not grow with the fleet,
# it answers every robot's parameter requests, and one pass takes a bounded share of a flood.
add_executable(hk_controller_fleet_test node/controller_fleet_test.cpp
  node/controller_telemetry_test.cpp)
target_link_libraries(hk_controller_fleet_test PRIVATE hk_controller_node Catch2::Catch2WithMain)
add_test(NAME integration.controller_fleet COMMAND hk_controller_fleet_test)
set_tests_properties(integration.controller_fleet PROPERTIES LABELS integration TIMEOUT 120
  RESOURCE_LOCK dds_shared_memory)
# The fleet's daemons as real processes (issue 16): a fleet plant and a single plant against one
# fleet controller; a stalled and a killed plant, bad frames and a parameter for one robot, and
# checkpoints per robot.
add_test(NAME integration.fleet
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/fleet_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(integration.fleet PROPERTIES LABELS integration TIMEOUT 300
  RESOURCE_LOCK dds_shared_memory)
