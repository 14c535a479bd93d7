# SPDX-License-Identifier: Apache-2.0
# hk_monitor: the monitor's analysis (det A and singular values, short-time Fourier transforms,
# per-robot records and figure scripts), plain C++ on Eigen and FFTW. hk-monitor: the daemon.
add_library(hk_monitor STATIC
  src/model_matrix_analysis.cpp
  src/short_time_fourier.cpp
  src/robot_analysis.cpp
  src/robot_records.cpp
  src/figure_script.cpp
  src/figure_renderer.cpp
  src/record_table.cpp
  src/experiment_signatures.cpp)
target_include_directories(hk_monitor PUBLIC include)
target_link_libraries(hk_monitor PUBLIC hk_common Eigen3::Eigen PkgConfig::FFTW3)

add_executable(hk-monitor daemon/monitor_main.cpp)
target_link_libraries(hk-monitor PRIVATE hk_monitor hk_common_dds CLI11::CLI11
  nlohmann_json::nlohmann_json)

# hk-signatures: an experiment's signatures from the monitor's records (deploy/experiment.sh).
add_executable(hk-signatures tools/signatures_main.cpp)
target_link_libraries(hk-signatures PRIVATE hk_monitor hk_common hk_idl CLI11::CLI11
  nlohmann_json::nlohmann_json)
install(TARGETS hk-monitor hk-signatures RUNTIME DESTINATION bin)
