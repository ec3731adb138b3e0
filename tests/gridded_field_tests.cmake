# Tests of GriddedField (domain) and LocalCartesianMapping (meander_geodesy), and the exact
# clearance properties (clearance_tests.cpp: segments, routes, thinned goto legs, the latter
# from meander_report); included from tests/CMakeLists.txt.
add_executable(gridded_field_tests ${CMAKE_CURRENT_LIST_DIR}/gridded_field_tests.cpp
               ${CMAKE_CURRENT_LIST_DIR}/clearance_tests.cpp)
target_link_libraries(gridded_field_tests PRIVATE meander_domain meander_geodesy meander_report
                      Catch2::Catch2WithMain meander_options)
add_test(NAME gridded_field_tests COMMAND gridded_field_tests)
