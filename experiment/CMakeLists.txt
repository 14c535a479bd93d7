# SPDX-License-Identifier: Apache-2.0
# hk_experiment: a scenario's plant, controller and monitor libraries in one process, in lockstep,
# with no DDS (the records of the distributed lockstep run, in seconds). hk-experiment: scenario
# file -> config -> LockstepExperiment.
add_library(hk_experiment STATIC src/lockstep_experiment.cpp)
target_include_directories(hk_experiment PUBLIC include)
target_link_libraries(hk_experiment PUBLIC hk_plant hk_controller hk_monitor)

# Its flags are the daemons' own (plant_flags, controller_flags, monitor_flags, the parameter
# table's) and its schedule is read as hk-param reads it: the node libraries are linked for
# those, no participant is made.
add_executable(hk-experiment tools/experiment_main.cpp tools/scenario_config.cpp)
target_include_directories(hk-experiment PRIVATE tools ${PROJECT_SOURCE_DIR}/controller/tools)
target_link_libraries(hk-experiment PRIVATE hk_experiment hk_plant_node hk_controller_node
  hk_monitor_node CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS hk-experiment RUNTIME DESTINATION bin)
