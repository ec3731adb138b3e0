# Uncertainty from data (issue 13): config/uncertainty_calibration.* and the mission keys
# uncertainty.ensemble / uncertainty.calibration. Included from tests/CMakeLists.txt. The file
# tests read what tests/data/write_uncertainty_data.py writes with /usr/bin/python3, netCDF4 and
# numpy (an independent writer that also records numpy's own quantiles); without them those
# tests warn and skip.
set(meander_uncertainty_python "")
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_uncertainty_rc
                OUTPUT_QUIET ERROR_QUIET)
if(meander_uncertainty_rc EQUAL 0)
  set(meander_uncertainty_python /usr/bin/python3)
endif()
add_executable(uncertainty_calibration_tests ${CMAKE_CURRENT_LIST_DIR}/uncertainty_calibration_tests.cpp)
target_link_libraries(uncertainty_calibration_tests PRIVATE meander_config meander_netcdf_c Catch2::Catch2WithMain
                      nlohmann_json::nlohmann_json meander_options)
target_compile_definitions(uncertainty_calibration_tests PRIVATE
                           MEANDER_TEST_PYTHON="${meander_uncertainty_python}"
                           MEANDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MEANDER_UNCERTAINTY_WRITER="${CMAKE_CURRENT_LIST_DIR}/data/write_uncertainty_data.py")
add_test(NAME uncertainty_calibration_tests COMMAND uncertainty_calibration_tests)
