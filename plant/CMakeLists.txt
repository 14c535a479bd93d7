# SPDX-License-Identifier: Apache-2.0
# hk_plant: the ODE worlds (two-wheeled robot, spherical robot with axis or IR sensors, flat
# ground or basin), plain C++ on ODE (double precision, found at the top level via pkg-config).
add_library(hk_plant STATIC
  src/plant_config.cpp
  src/ode_world.cpp
  src/paraboloid_basin.cpp
  src/terrain.cpp
  src/robot_body.cpp
  src/wheeled_robot.cpp
  src/snake_robot.cpp
  src/sphere_robot.cpp
  src/infrared_sensors.cpp
  src/plant.cpp)
target_include_directories(hk_plant PUBLIC include)
target_link_libraries(hk_plant PUBLIC PkgConfig::ODE)

# hk_plant_node: a plant between its DDS topics (plant/node): the loop and its telemetry thread.
add_library(hk_plant_node STATIC node/src/plant_node.cpp node/src/plant_flags.cpp)
target_include_directories(hk_plant_node PUBLIC node/include)
target_link_libraries(hk_plant_node PUBLIC hk_plant hk_common_daemon)

# hk-plant: flags -> config -> plant, participant -> node.
add_executable(hk-plant daemon/plant_main.cpp)
target_link_libraries(hk-plant PRIVATE hk_plant_node CLI11::CLI11)
install(TARGETS hk-plant RUNTIME DESTINATION bin)
