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

# Sanitizers for Meander's own targets (docs/hardening.md): MEANDER_SANITIZE=address,undefined or
# thread (clang or GCC; the UBSan exclusion for CAF's headers needs clang). Every finding aborts
# (-fno-sanitize-recover), so it fails the test that met it. Libraries from Debian (CAF, yaml-cpp,
# netCDF-C, libstdc++) are not instrumented; see the suppression files in tests/sanitizers/.
set(MEANDER_SANITIZE "" CACHE STRING "Sanitizers for the project's targets: address,undefined | thread | empty")
# libFuzzer harnesses (tests/fuzz/), clang only; they add address,undefined themselves.
option(MEANDER_FUZZ "Build the libFuzzer harnesses in tests/fuzz (clang only)" OFF)
if(MEANDER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MEANDER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(NOT MEANDER_SANITIZE)
    set(MEANDER_SANITIZE address,undefined)
  endif()
  # Coverage for libFuzzer in every project target; the harnesses link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MEANDER_SANITIZE)
  set(_meander_san -fsanitize=${MEANDER_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  if(MEANDER_SANITIZE MATCHES "undefined")
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      # UBSan's null and vptr checks stay on for Meander's code; CAF 0.17.6's headers trip
      # both, so they, and only they, are excluded there (the list says which and why).
      set(_meander_ignorelist ${PROJECT_SOURCE_DIR}/tests/sanitizers/ubsan_ignorelist.txt)
      list(APPEND _meander_san -fsanitize-ignorelist=${_meander_ignorelist})
      # Neither the generators nor ccache see the list's content: a digest of it in the flags
      # of the code it concerns (CAF's users, actors/CMakeLists.txt) rebuilds that code when
      # it changes.
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_meander_ignorelist})
      file(MD5 ${_meander_ignorelist} MEANDER_UBSAN_IGNORELIST_MD5)
    else()
      # GCC has no per-file exclusion: null and vptr go off everywhere, so say so loudly.
      message(WARNING "MEANDER_SANITIZE with ${CMAKE_CXX_COMPILER_ID}: UBSan's null and vptr "
                      "checks are turned off for all code (use clang to keep them on outside CAF)")
      list(APPEND _meander_san -fno-sanitize=null,vptr)
    endif()
  endif()
  add_compile_options(${_meander_san})
  add_link_options(-fsanitize=${MEANDER_SANITIZE})
  message(STATUS "Sanitizers: ${MEANDER_SANITIZE}")
endif()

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
