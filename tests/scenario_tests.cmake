# Scripted scenarios: the simulated glider and the scenario file format (included from
# tests/CMakeLists.txt after find_package(Catch2)). The `meander scenario` command itself is
# tested through CTest in tests/cli/scenario_cli_tests.cmake.
add_executable(scenario_tests ${CMAKE_CURRENT_LIST_DIR}/scenario_tests.cpp)
target_link_libraries(scenario_tests PRIVATE meander_config meander_domain Catch2::Catch2WithMain
                      meander_options)
target_compile_definitions(scenario_tests PRIVATE
                           MEANDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME scenario_tests COMMAND scenario_tests)

include(${CMAKE_CURRENT_LIST_DIR}/cli/scenario_cli_tests.cmake)
