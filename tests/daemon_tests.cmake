# `meander daemon`: unit tests of its pieces (no actor runtime). Included from
# tests/CMakeLists.txt.
add_executable(daemon_tests ${CMAKE_CURRENT_LIST_DIR}/daemon_tests.cpp)
target_link_libraries(daemon_tests PRIVATE meander_daemon meander_config meander_geodesy
                      Catch2::Catch2WithMain nlohmann_json::nlohmann_json meander_options)
add_test(NAME daemon_tests COMMAND daemon_tests)
