cmake_minimum_required(VERSION 3.25)
project(homeokinesis_dds VERSION 0.5.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(HK_SANITIZE "Build with AddressSanitizer and UBSan (unit tests only)" OFF)
option(HK_NATIVE "Compile with -march=native (benchmarks)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(HK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HK_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Catch2 2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

enable_testing()
include(CTest)
include(Catch)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(controller)
add_subdirectory(plant)
add_subdirectory(monitor)
add_subdirectory(tests)

# `cmake --install`: the daemons in bin/, the profiles and the README where the systemd units of
# deploy/systemd/ expect them (HK_PROFILES_DIR=<prefix>/share/homeokinesis-dds/profiles).
install(DIRECTORY deploy/profiles DESTINATION share/homeokinesis-dds)
install(PROGRAMS deploy/shm-clean.sh DESTINATION share/homeokinesis-dds)
install(PROGRAMS deploy/security/make-security.sh DESTINATION share/homeokinesis-dds/security)
install(FILES deploy/security/governance.xml deploy/security/permissions.xml.in
        DESTINATION share/homeokinesis-dds/security)
install(FILES README.md DESTINATION share/doc/homeokinesis-dds)
