# The forecast ingestion and current interpolation actors (CAF's test scheduler), the battery
# fallback through the real coordinator and pool, and PlannerRuntime on the real scheduler
# (included from tests/CMakeLists.txt after find_package(Catch2)).
add_executable(runtime_tests ${CMAKE_CURRENT_LIST_DIR}/runtime_tests.cpp)
target_link_libraries(runtime_tests PRIVATE meander_actors meander_config meander_netcdf
                      Catch2::Catch2WithMain meander_options)
add_test(NAME runtime_tests COMMAND runtime_tests)
