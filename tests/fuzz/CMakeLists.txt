# libFuzzer harnesses (docs/hardening.md), built when MEANDER_FUZZ is on (clang only; the top
# CMakeLists.txt then instruments every project target with address,undefined and
# fuzzer-no-link). Run them with scripts/fuzz.sh or `make fuzz`; they are not CTest tests.
set(MEANDER_FUZZERS)
function(meander_fuzzer name)
  add_executable(${name} ${CMAKE_CURRENT_LIST_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} meander_options)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  set(MEANDER_FUZZERS ${MEANDER_FUZZERS} ${name} PARENT_SCOPE)
endfunction()

meander_fuzzer(fuzz_mission_yaml meander_config)
meander_fuzzer(fuzz_scenario_yaml meander_config)
target_compile_definitions(fuzz_scenario_yaml PRIVATE MEANDER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
meander_fuzzer(fuzz_daemon_yaml meander_config)
meander_fuzzer(fuzz_telemetry_line meander_daemon meander_geodesy)
meander_fuzzer(fuzz_status_json meander_daemon meander_geodesy)
meander_fuzzer(fuzz_netcdf meander_forecast meander_netcdf_c)
meander_fuzzer(fuzz_keepout_geojson meander_config)

add_custom_target(fuzzers DEPENDS ${MEANDER_FUZZERS})
