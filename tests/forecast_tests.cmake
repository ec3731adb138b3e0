# Tests of the netCDF forecast reader (meander_netcdf). Included from tests/CMakeLists.txt.
# Fixtures are written at test time into a temporary directory with the netCDF-C API; one test
# also builds a realistic HYCOM header from CDL with ncgen (netcdf-bin) and is skipped without it.
add_executable(forecast_tests ${CMAKE_CURRENT_LIST_DIR}/forecast_tests.cpp)
target_link_libraries(forecast_tests PRIVATE meander_netcdf meander_netcdf_c Catch2::Catch2WithMain
                      Threads::Threads meander_options)
find_program(MEANDER_NCGEN ncgen)
if(MEANDER_NCGEN)
  target_compile_definitions(forecast_tests PRIVATE MEANDER_NCGEN="${MEANDER_NCGEN}")
endif()
# The bit-identity test against netCDF4-python (tests/data/write_packed_reference.py) needs
# /usr/bin/python3 with netCDF4 and numpy; without them it warns and is skipped.
set(meander_forecast_python "")
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy"
                RESULT_VARIABLE meander_forecast_python_rc OUTPUT_QUIET ERROR_QUIET)
if(meander_forecast_python_rc EQUAL 0)
  set(meander_forecast_python /usr/bin/python3)
endif()
target_compile_definitions(forecast_tests PRIVATE
  MEANDER_TEST_PYTHON="${meander_forecast_python}"
  MEANDER_PACKED_REFERENCE="${CMAKE_CURRENT_LIST_DIR}/data/write_packed_reference.py")
add_test(NAME forecast_tests COMMAND forecast_tests)
