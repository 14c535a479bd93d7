# SPDX-License-Identifier: Apache-2.0
# Benchmarks: numbers, not asserts. deploy/bench.sh builds them in Release with -march=native and
# writes their JSON into out/bench/.
add_executable(hk_controller_bench controller_bench.cpp)
# White-box: the FLOP counts of the private time-loop error (controller/src).
target_include_directories(hk_controller_bench PRIVATE .. ${PROJECT_SOURCE_DIR}/controller/src)
target_link_libraries(hk_controller_bench PRIVATE hk_controller)

add_executable(hk_plant_bench plant_bench.cpp)
target_link_libraries(hk_plant_bench PRIVATE hk_plant nlohmann_json::nlohmann_json)

add_executable(hk_dds_ping_pong dds_ping_pong.cpp)
target_link_libraries(hk_dds_ping_pong PRIVATE hk_common_daemon CLI11::CLI11 nlohmann_json::nlohmann_json)
