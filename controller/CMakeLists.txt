# SPDX-License-Identifier: Apache-2.0
# hk_controller: the homeokinetic controller and forward model (Eq. 1-12), pure C++ on Eigen.
add_library(hk_controller STATIC
  src/parameter_table.cpp
  src/kernels/padded_linear_algebra.cpp
  src/kernels/motor_tanh.cpp
  src/kernels/matrix_vector.cpp
  src/clipped_updates.cpp
  src/time_loop_error.cpp
  src/forward_model.cpp
  src/homeokinetic_controller.cpp
  src/checkpoint.cpp
  src/sensor_log.cpp
  src/sensor_frame_check.cpp
  src/frame_session.cpp
  src/parameter_requests.cpp
  src/motor_log.cpp)
# src/ is private: the small-matrix kernels (src/kernels/) and the time-loop error's workspace are
# seen by this library and by its white-box tests only.
target_include_directories(hk_controller PUBLIC include PRIVATE src)
target_link_libraries(hk_controller PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json hk_common)

# hk-replay: the reference step over a recorded sensor log (docs/design.md, "The reference step").
add_executable(hk-replay replay/replay_main.cpp)
target_include_directories(hk-replay PRIVATE tools)
target_link_libraries(hk-replay PRIVATE hk_controller hk_idl CLI11::CLI11)
install(TARGETS hk-replay RUNTIME DESTINATION bin)

# hk_controller_node: the controller of one robot between its DDS topics (controller/node): the
# real-time loop, and the telemetry thread beside it.
add_library(hk_controller_node STATIC
  node/src/controller_telemetry.cpp
  node/src/controller_node.cpp
  node/src/controller_robot.cpp
  node/src/parameter_commands.cpp
  node/src/controller_flags.cpp)
target_include_directories(hk_controller_node PUBLIC node/include)
target_link_libraries(hk_controller_node PUBLIC hk_controller hk_common_daemon)

# hk-controller: flags -> config -> participant -> node.
add_executable(hk-controller daemon/controller_main.cpp)
target_include_directories(hk-controller PRIVATE tools)
target_link_libraries(hk-controller PRIVATE hk_controller_node CLI11::CLI11)
install(TARGETS hk-controller RUNTIME DESTINATION bin)

# hk-param: list, get and set a running controller's parameters over hk/params.
add_executable(hk-param tools/param_main.cpp)
target_link_libraries(hk-param PRIVATE hk_controller_node CLI11::CLI11)
install(TARGETS hk-param RUNTIME DESTINATION bin)
