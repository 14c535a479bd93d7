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
