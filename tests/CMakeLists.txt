find_package(Catch2 2.13 REQUIRED)

# One Catch2 binary per library.
add_executable(domain_tests
  domain_fields_tests.cpp
  domain_cost_tests.cpp
  domain_graph_tests.cpp
  domain_search_tests.cpp
  domain_scan_tests.cpp
  domain_planner_tests.cpp
  domain_enum_tests.cpp
  domain_route_property_tests.cpp
  domain_evaluation_tests.cpp
  domain_refine_tests.cpp
)
# nlohmann_json only to read tests/data/zermelo_reference.json (the domain library has no JSON).
target_link_libraries(domain_tests PRIVATE meander_domain Catch2::Catch2WithMain
                      nlohmann_json::nlohmann_json meander_options)
target_compile_definitions(domain_tests PRIVATE MEANDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME domain_tests COMMAND domain_tests)

add_executable(config_tests config_tests.cpp forecast_mission_tests.cpp keep_out_config_tests.cpp)
target_link_libraries(config_tests PRIVATE meander_config meander_netcdf_c Catch2::Catch2WithMain meander_options)
add_test(NAME config_tests COMMAND config_tests)

add_executable(report_tests report_tests.cpp operator_outputs_tests.cpp plot_layers_tests.cpp plot_tests.cpp)
target_link_libraries(report_tests PRIVATE meander_report meander_geodesy Catch2::Catch2WithMain nlohmann_json::nlohmann_json meander_options)
add_test(NAME report_tests COMMAND report_tests)
add_executable(operator_text_tests operator_text_tests.cpp)
target_link_libraries(operator_text_tests PRIVATE meander_report meander_geodesy Catch2::Catch2WithMain
                      nlohmann_json::nlohmann_json meander_options)
add_test(NAME operator_text_tests COMMAND operator_text_tests)

# Keep-out zones: the exact predicate, and random missions whose routes and thinned legs keep
# out of them (the thinning lives in meander_report).
add_executable(keep_out_tests keep_out_tests.cpp keep_out_mission_tests.cpp)
target_link_libraries(keep_out_tests PRIVATE meander_report Catch2::Catch2WithMain meander_options)
add_test(NAME keep_out_tests COMMAND keep_out_tests)

include(${CMAKE_CURRENT_SOURCE_DIR}/forecast_tests.cmake)

# The ROMS reader (issue 11): its pure pieces, and files that tests/data/write_roms_forecast.py
# writes with python3-netcdf4 and numpy (file tests warn and skip without them).
set(meander_roms_python "")
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_roms_rc
                OUTPUT_QUIET ERROR_QUIET)
if(meander_roms_rc EQUAL 0)
  set(meander_roms_python /usr/bin/python3)
endif()
add_executable(roms_tests roms_tests.cpp)
target_link_libraries(roms_tests PRIVATE meander_forecast meander_netcdf_c Catch2::Catch2WithMain meander_options)
target_compile_definitions(roms_tests PRIVATE MEANDER_TEST_PYTHON="${meander_roms_python}"
                           MEANDER_ROMS_WRITER="${CMAKE_CURRENT_SOURCE_DIR}/data/write_roms_forecast.py")
add_test(NAME roms_tests COMMAND roms_tests)
include(${CMAKE_CURRENT_SOURCE_DIR}/gridded_field_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/error_field_tests.cmake)

# Command-line behaviour of build/bin/meander (expected output, WILL_FAIL for bad input).
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/floor_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/gis_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/operator_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/roms_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/split_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/provider_cli_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/actor_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/actor_scan_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/battery_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenario_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/runtime_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/daemon_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/session_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/uncertainty_calibration_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/uncertainty_cli_tests.cmake)

# The systemd unit (config/systemd/meander-daemon@.service): `systemd-analyze verify` must be
# clean; skipped where systemd-analyze is not installed (tests/systemd/verify_unit.sh).
add_test(NAME systemd_unit_verifies_clean
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/systemd/verify_unit.sh
                 ${PROJECT_SOURCE_DIR}/config/systemd/meander-daemon@.service $<TARGET_FILE:meander>)
set_tests_properties(systemd_unit_verifies_clean PROPERTIES SKIP_RETURN_CODE 77 LABELS systemd)

# libFuzzer harnesses (MEANDER_FUZZ=ON, clang): tests/fuzz/, docs/hardening.md.
if(MEANDER_FUZZ)
  add_subdirectory(fuzz)
endif()

# MEANDER_SANITIZE with UBSan (clang): the canary that proves CAF's exclusion hides nothing of
# ours (tests/sanitizers/ubsan_canary.cpp): CAF alone runs clean, our null and vptr faults report.
if(MEANDER_SANITIZE MATCHES "undefined" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND NOT MEANDER_FUZZ)
  add_executable(ubsan_canary ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/ubsan_canary.cpp)
  target_link_libraries(ubsan_canary PRIVATE meander_caf meander_options)
  add_test(NAME ubsan_canary_caf_clean COMMAND ubsan_canary)
  add_test(NAME ubsan_canary_null COMMAND ubsan_canary null)
  add_test(NAME ubsan_canary_vptr COMMAND ubsan_canary vptr)
  # Passes when UBSan names the canary's own line (the exit code is then not looked at).
  set_tests_properties(ubsan_canary_null PROPERTIES PASS_REGULAR_EXPRESSION
                       "ubsan_canary.cpp:[0-9]+:[0-9]+: runtime error: reference binding to null pointer")
  set_tests_properties(ubsan_canary_vptr PROPERTIES PASS_REGULAR_EXPRESSION
                       "ubsan_canary.cpp:[0-9]+:[0-9]+: runtime error: downcast of address")
endif()

# `meander evaluate` (docs/evaluation.md): determinism over worker counts, output consistency,
# bad studies (tests/cli/evaluate_cli.sh).
add_test(NAME evaluate_cli
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/evaluate_cli.sh $<TARGET_FILE:meander> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/evaluate_cli)
set_tests_properties(evaluate_cli PROPERTIES LABELS "cli;evaluate" TIMEOUT 300)
# `meander evaluate --serve/--nodes` (docs/evaluation.md "Across machines"): two worker nodes on
# loopback, one killed mid-study; a silent node; another study; bad options
# (tests/cli/evaluate_distributed.sh).
add_test(NAME evaluate_distributed
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/evaluate_distributed.sh $<TARGET_FILE:meander> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/evaluate_distributed)
set_tests_properties(evaluate_distributed PROPERTIES LABELS "cli;evaluate" TIMEOUT 300)
