# SPDX-License-Identifier: Apache-2.0
# libFuzzer harnesses (configure with clang++ and -DHK_FUZZ=ON; deploy/test.sh does). Each runs
# for HK_FUZZ_SECONDS in ctest (label "fuzz") from its seed corpus in corpus/NAME/; inputs it
# finds go to the build tree, crashes to crash-NAME-* there. A crash found is kept as a seed in
# corpus/NAME/ (a regression test from then on: libFuzzer runs every seed first).
set(HK_FUZZ_SECONDS 15 CACHE STRING "seconds each fuzzer runs in ctest")
function(hk_add_fuzzer name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  add_test(NAME fuzz.${name}
    COMMAND ${name}_fuzz -max_total_time=${HK_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/crash-${name}-
            ${CMAKE_CURRENT_BINARY_DIR}/found/${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  add_dependencies(hk_fuzzers ${name}_fuzz)
endfunction()
add_custom_target(hk_fuzzers)
hk_add_fuzzer(sensor_log hk_controller)
hk_add_fuzzer(checkpoint hk_controller)
hk_add_fuzzer(wire_samples hk_controller hk_plant hk_monitor hk_idl)
target_include_directories(wire_samples_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/controller/node/include)
hk_add_fuzzer(config hk_controller hk_common CLI11::CLI11)
hk_add_fuzzer(robot_roster hk_common)
hk_add_fuzzer(record_table hk_monitor)
target_include_directories(config_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/controller/tools)
hk_add_fuzzer(dashboard_requests hk_dashboard nlohmann_json::nlohmann_json)
hk_add_fuzzer(foxglove_requests hk_dashboard nlohmann_json::nlohmann_json)
