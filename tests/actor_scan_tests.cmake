# Deterministic tests of the departure-time scanner on CAF's test scheduler (included from
# tests/CMakeLists.txt after find_package(Catch2)).
add_executable(actor_scan_tests ${CMAKE_CURRENT_LIST_DIR}/actor_scan_tests.cpp)
target_link_libraries(actor_scan_tests PRIVATE meander_actors Catch2::Catch2WithMain meander_options)
add_test(NAME actor_scan_tests COMMAND actor_scan_tests)
