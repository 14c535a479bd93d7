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
  src/basin_figure.cpp
  src/record_table.cpp
  src/experiment_signatures.cpp
  src/sample_admission.cpp
  src/robot_monitor.cpp
  src/body_motion.cpp
  src/circulation_laps.cpp
  src/frequency_episodes.cpp
  src/joint_modes.cpp
  src/snake_figure.cpp)
target_include_directories(hk_monitor PUBLIC include)
target_link_libraries(hk_monitor PUBLIC hk_common Eigen3::Eigen PkgConfig::FFTW3)

# hk_monitor_node: the monitor between the DDS topics (monitor/node).
add_library(hk_monitor_node STATIC
  node/src/monitor_node.cpp
  node/src/monitor_view.cpp
  node/src/foxglove_relay.cpp
  node/src/monitor_flags.cpp)
target_include_directories(hk_monitor_node PUBLIC node/include)
# hk_controller_node for the parameter requests' words (parameter_commands.hpp), the dashboard's.
target_link_libraries(hk_monitor_node PUBLIC hk_monitor hk_dashboard hk_controller_node
  hk_common_daemon)

# hk-monitor: flags -> config -> participant -> node.
add_executable(hk-monitor daemon/monitor_main.cpp)
target_link_libraries(hk-monitor PRIVATE hk_monitor_node CLI11::CLI11)

# hk-signatures: an experiment's signatures from the monitor's records (deploy/experiment.sh).
add_executable(hk-signatures tools/signatures_main.cpp)
target_link_libraries(hk-signatures PRIVATE hk_monitor hk_common hk_idl CLI11::CLI11
  nlohmann_json::nlohmann_json)
install(TARGETS hk-monitor hk-signatures RUNTIME DESTINATION bin)
