# Tests of GriddedField (domain) and LocalCartesianMapping (meander_geodesy); included from
# tests/CMakeLists.txt.
add_executable(gridded_field_tests ${CMAKE_CURRENT_LIST_DIR}/gridded_field_tests.cpp)
target_link_libraries(gridded_field_tests PRIVATE meander_domain meander_geodesy Catch2::Catch2WithMain
                      meander_options)
add_test(NAME gridded_field_tests COMMAND gridded_field_tests)
