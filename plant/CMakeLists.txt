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
  src/sphere_robot.cpp
  src/infrared_sensors.cpp
  src/plant.cpp)
target_include_directories(hk_plant PUBLIC include)
target_link_libraries(hk_plant PUBLIC PkgConfig::ODE)

# hk-plant: the plant as a DDS daemon (thin wiring of hk_plant to hk_common_dds).
add_executable(hk-plant daemon/plant_main.cpp)
target_link_libraries(hk-plant PRIVATE hk_plant hk_common_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS hk-plant RUNTIME DESTINATION bin)
