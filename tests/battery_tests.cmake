# The glider energy model and the battery monitor on CAF's test scheduler (included from
# tests/actor_more_tests.cmake when present).
add_executable(battery_tests ${CMAKE_CURRENT_LIST_DIR}/battery_tests.cpp)
target_link_libraries(battery_tests PRIVATE meander_actors Catch2::Catch2WithMain meander_options)
add_test(NAME battery_tests COMMAND battery_tests)
