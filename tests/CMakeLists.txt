# Tests. Labels: "unit" (in-process Catch2; also run under ASan + UBSan), "cli" (real
# executables on real files). Benchmarks (bench/) are built here and run by deploy/bench.sh.

set(HK_TEST_PROPERTIES LABELS unit)

add_executable(hk_unit_tests
  common/atomic_file_test.cpp
  common/fixed_rate_loop_test.cpp
  controller/parameter_table_test.cpp
  controller/time_loop_error_test.cpp
  controller/forward_model_test.cpp
  controller/homeokinetic_controller_test.cpp
  controller/paper_scenarios_test.cpp
  controller/checkpoint_test.cpp
  controller/sensor_log_test.cpp)
target_include_directories(hk_unit_tests PRIVATE .)
target_link_libraries(hk_unit_tests PRIVATE hk_controller hk_common Catch2::Catch2WithMain)
catch_discover_tests(hk_unit_tests PROPERTIES LABELS unit)

add_executable(hk_plant_tests
  plant/wheeled_robot_test.cpp
  plant/sphere_robot_test.cpp
  plant/infrared_and_basin_test.cpp)
target_link_libraries(hk_plant_tests PRIVATE hk_plant Catch2::Catch2WithMain)
catch_discover_tests(hk_plant_tests PROPERTIES LABELS unit)

add_executable(hk_wire_tests idl/wire_roundtrip_test.cpp)
target_link_libraries(hk_wire_tests PRIVATE hk_idl hk_common Catch2::Catch2WithMain)
catch_discover_tests(hk_wire_tests PROPERTIES LABELS unit)

# The step must not allocate: operator new is counted, and malloc & co. are wrapped at link
# time for every object of this test and of hk_controller (Eigen allocates with malloc).
add_executable(hk_step_allocation_test controller/step_allocation_test.cpp)
target_include_directories(hk_step_allocation_test PRIVATE .)
target_link_libraries(hk_step_allocation_test PRIVATE hk_controller Catch2::Catch2WithMain)
target_link_options(hk_step_allocation_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=aligned_alloc
  -Wl,--wrap=posix_memalign)
catch_discover_tests(hk_step_allocation_test PROPERTIES LABELS unit)

# hk-replay as users run it: golden output, every bad-input case, and an independent NumPy
# implementation of the reference step on random inputs.
find_program(HK_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME replay.cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay_cli_test.sh $<TARGET_FILE:hk-replay>
          ${CMAKE_CURRENT_SOURCE_DIR}/replay)
add_test(NAME replay.matches_independent_reference
  COMMAND ${HK_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay/independent_reference.py
          $<TARGET_FILE:hk-replay>)
set_tests_properties(replay.cli replay.matches_independent_reference PROPERTIES
  LABELS cli TIMEOUT 300)

add_subdirectory(bench)
