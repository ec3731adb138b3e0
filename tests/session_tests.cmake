# PlanSession, the daemon's and scenario runner's shared handling of runtime events, with a real
# PlannerRuntime writing into a temporary folder (included from tests/CMakeLists.txt).
add_executable(session_tests ${CMAKE_CURRENT_LIST_DIR}/session_tests.cpp)
target_link_libraries(session_tests PRIVATE meander_session meander_netcdf Catch2::Catch2WithMain
                      nlohmann_json::nlohmann_json meander_options)
add_test(NAME session_tests COMMAND session_tests)
