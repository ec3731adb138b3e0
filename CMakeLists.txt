cmake_minimum_required(VERSION 3.18)
project(meander VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the planner is useless unoptimised and the benchmarks report -O2 figures.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# One INTERFACE target carries the language standard and the warnings for every library.
add_library(meander_options INTERFACE)
target_compile_features(meander_options INTERFACE cxx_std_17)
target_compile_options(meander_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(domain)
add_subdirectory(config)
add_subdirectory(actors)
add_subdirectory(apps)
add_subdirectory(tests)
