# Tests of the netCDF forecast reader (meander_netcdf). Included from tests/CMakeLists.txt.
# Fixtures are written at test time into a temporary directory with the netCDF-C API; one test
# also builds a realistic HYCOM header from CDL with ncgen (netcdf-bin) and is skipped without it.
add_executable(forecast_tests ${CMAKE_CURRENT_LIST_DIR}/forecast_tests.cpp
               ${CMAKE_CURRENT_LIST_DIR}/forecast_provider_tests.cpp)
target_link_libraries(forecast_tests PRIVATE meander_netcdf meander_netcdf_c Catch2::Catch2WithMain
                      Threads::Threads nlohmann_json::nlohmann_json meander_options)
# The provider tests (issue 11) also read files tests/data/write_provider_forecasts.py writes
# with /usr/bin/python3 and netCDF4 (an independent writer); without them those tests warn and
# skip.
set(meander_provider_python "")
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_provider_rc
                OUTPUT_QUIET ERROR_QUIET)
if(meander_provider_rc EQUAL 0)
  set(meander_provider_python /usr/bin/python3)
endif()
target_compile_definitions(forecast_tests PRIVATE MEANDER_TEST_PYTHON="${meander_provider_python}"
                           MEANDER_PROVIDER_WRITER="${CMAKE_CURRENT_LIST_DIR}/data/write_provider_forecasts.py")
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
# The seam tests read files that tests/data/write_seam_forecast.py writes with python3-netcdf4
# and numpy (an independent writer); without them those tests warn and skip.
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_seam_rc
                OUTPUT_QUIET ERROR_QUIET)
if(meander_seam_rc EQUAL 0)
  target_compile_definitions(forecast_tests PRIVATE MEANDER_TEST_PYTHON="/usr/bin/python3")
endif()
target_compile_definitions(forecast_tests PRIVATE
                           MEANDER_SEAM_WRITER="${CMAKE_CURRENT_LIST_DIR}/data/write_seam_forecast.py")
