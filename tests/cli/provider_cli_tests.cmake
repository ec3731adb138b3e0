# The forecast's provider and `meander bench forecast FILE` through the command line (issue 11),
# included from tests/CMakeLists.txt after cli_tests.cmake (its meander_cli_expect).
# tests/data/write_provider_forecasts.py writes small HYCOM and Copernicus files with
# python3-netcdf4 (an independent writer) whose global attributes follow each provider's
# conventions, one with hostile attributes, and two HYCOM runs from different institutions.
# `meander plan` must name the provider in its summary and route.json (checked by
# tests/cli/check_route_provider.py: strict UTF-8 JSON, no control characters, bounded), warn
# on a series whose files disagree, and `bench forecast FILE` must report the file's chunking
# and refuse bad arguments with exit 2. Timings are printed, never asserted. The argument
# errors that need no file are registered without python; the rest need /usr/bin/python3
# with netCDF4 and numpy.

if(NOT TARGET meander)
  return()
endif()

set(provider_dir ${MEANDER_CLI_BINARY_DIR}/provider)
file(MAKE_DIRECTORY ${provider_dir})

# --- bench forecast FILE: argument errors that need no forecast file -------------------------
meander_cli_expect(NAME cli_bench_forecast_file_missing
                   ARGS bench forecast ${provider_dir}/no_such.nc EXIT 2
                   STDERR "bench forecast: .*no_such\\.nc: no such file")
meander_cli_expect(NAME cli_bench_forecast_box_needs_a_file
                   ARGS bench forecast --box 1,2,3,4 EXIT 2
                   STDERR "bench forecast: --box, --depth-max and --hours need a forecast FILE")
meander_cli_expect(NAME cli_bench_paper_takes_no_file
                   ARGS bench paper ${provider_dir}/x.nc EXIT 2
                   STDERR "bench paper: takes no FILE")
meander_cli_expect(NAME cli_bench_forecast_file_not_netcdf
                   ARGS bench forecast ${PROJECT_SOURCE_DIR}/config/examples/jet_sp1.yaml EXIT 2
                   STDERR "bench forecast: .*jet_sp1\\.yaml: cannot open as netCDF")

# --- the python-written files ----------------------------------------------------------------
set(meander_provider_cli_python "")
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  set(meander_provider_cli_python /usr/bin/python3)
else()
  message(STATUS "tests/cli: no /usr/bin/python3 with netCDF4 and numpy; provider CLI tests not registered")
  return()
endif()

add_test(NAME cli_provider_write_forecasts
         COMMAND ${meander_provider_cli_python} ${PROJECT_SOURCE_DIR}/tests/data/write_provider_forecasts.py
                 ${provider_dir})
set_tests_properties(cli_provider_write_forecasts PROPERTIES FIXTURES_SETUP provider_files LABELS cli)

# mission_<name>.yaml over the files' 74..73 W, 39..40 N, departing 2 h after the first run.
function(meander_provider_mission name files)
  file(WRITE ${provider_dir}/mission_${name}.yaml
       "field:\n"
       "  kind: forecast\n"
       "  files: [${files}]\n"
       "  dive_profiles: [[0, 20]]\n"
       "vehicle: { speed: 0.3 }\n"
       "domain:  { lon: [-73.9, -73.1], lat: [39.2, 39.8] }\n"
       "graph:   { spacing: 4000, connectivity: 16 }\n"
       "search:  { algorithm: A*TVE }\n"
       "mission:\n"
       "  start: { lon: -73.8, lat: 39.5 }\n"
       "  goal:  { lon: -73.2, lat: 39.5 }\n"
       "  departure_time: \"2024-06-01T02:00:00Z\"\n")
endfunction()
meander_provider_mission(navo "hycom_navo.nc")
meander_provider_mission(series "hycom_navo.nc, hycom_fnmoc.nc")
meander_provider_mission(hostile "hostile.nc")

set(provider_check ${PROJECT_SOURCE_DIR}/tests/cli/check_route_provider.py)
meander_cli_expect(NAME cli_plan_names_the_forecast_provider_and_run
                   ARGS plan --config ${provider_dir}/mission_navo.yaml --out ${provider_dir}/out_navo
                   EXIT 0
                   STDOUT "forecast +Naval Oceanographic Office, HYCOM GOFS 3\\.1 \\(expt_93\\.0\\); run 2024-06-01T00:00:00Z, 2\\.0 h before the departure, [0-9.]+ [hd] before now.*status +found"
                   CLEAN_DIR ${provider_dir}/out_navo
                   FILES ${provider_dir}/out_navo/route.json)
add_test(NAME cli_plan_route_json_names_the_provider
         COMMAND ${meander_provider_cli_python} ${provider_check} ${provider_dir}/out_navo/route.json
                 --provider "Naval Oceanographic Office, HYCOM GOFS 3.1 (expt_93.0)")
# A series from two institutions: the newest run's provider, and a warning on stderr and in
# route.json.
meander_cli_expect(NAME cli_plan_warns_of_a_series_from_two_providers
                   ARGS plan --config ${provider_dir}/mission_series.yaml --out ${provider_dir}/out_series
                   EXIT 0
                   STDERR "meander: warning: .*hycom_navo\\.nc, .*hycom_fnmoc\\.nc: the files of this series name 2 different providers"
                   STDOUT "forecast +Fleet Numerical Meteorology and Oceanography Center, HYCOM archive file; run 2024-06-01T12:00:00Z"
                   CLEAN_DIR ${provider_dir}/out_series
                   FILES ${provider_dir}/out_series/route.json)
add_test(NAME cli_plan_route_json_carries_the_series_warning
         COMMAND ${meander_provider_cli_python} ${provider_check} ${provider_dir}/out_series/route.json
                 --provider "Fleet Numerical Meteorology and Oceanography Center, HYCOM archive file"
                 --warning "2 different providers")
# Hostile attributes (10 kB, escapes, invalid UTF-8): cleaned and capped, JSON valid.
meander_cli_expect(NAME cli_plan_cleans_a_hostile_provider
                   ARGS plan --config ${provider_dir}/mission_hostile.yaml --out ${provider_dir}/out_hostile
                   EXIT 0
                   STDOUT "forecast +Evil \\[2J \\]0;pwned Institute of Oceans [^\n]*\\.\\.\\.; run 2024-06-01T00:00:00Z"
                   CLEAN_DIR ${provider_dir}/out_hostile
                   FILES ${provider_dir}/out_hostile/route.json)
add_test(NAME cli_plan_route_json_of_a_hostile_provider_is_clean
         COMMAND ${meander_provider_cli_python} ${provider_check} ${provider_dir}/out_hostile/route.json
                 --prefix "Evil [2J ]0;pwned Institute of Oceans")
set_tests_properties(cli_plan_names_the_forecast_provider_and_run cli_plan_warns_of_a_series_from_two_providers
                     cli_plan_cleans_a_hostile_provider PROPERTIES FIXTURES_REQUIRED provider_files)
set_tests_properties(cli_plan_route_json_names_the_provider PROPERTIES
                     FIXTURES_REQUIRED provider_files DEPENDS cli_plan_names_the_forecast_provider_and_run LABELS cli)
set_tests_properties(cli_plan_route_json_carries_the_series_warning PROPERTIES
                     FIXTURES_REQUIRED provider_files DEPENDS cli_plan_warns_of_a_series_from_two_providers LABELS cli)
set_tests_properties(cli_plan_route_json_of_a_hostile_provider_is_clean PROPERTIES
                     FIXTURES_REQUIRED provider_files DEPENDS cli_plan_cleans_a_hostile_provider LABELS cli)

# --- bench forecast FILE on a small file -----------------------------------------------------
set(cop ${provider_dir}/copernicus.nc)
meander_cli_expect(NAME cli_bench_forecast_file
                   ARGS bench forecast ${cop} EXIT 0
                   STDOUT "provider +Mercator Ocean International, GLOBAL_ANALYSISFORECAST_PHY_001_024.*run +2024-06-01T00:00:00Z.*kept +49 times x 4 depths x 21 latitudes x 21 longitudes.*read +[0-9.]+ s.*bytes kept +[0-9.]+ MiB.*values/s.*peak RSS +[0-9]+ MiB \\(getrusage.*\\| uo \\| float \\| time 49, depth 4, latitude 21, longitude 21 \\| 1 x 4 x 21 x 21 \\| deflate 1, shuffle \\| 1\\.00 \\|.*verdict +well chunked")
meander_cli_expect(NAME cli_bench_forecast_file_subset
                   ARGS bench forecast ${cop} --box -73.8,39.2,-73.6,39.4 --depth-max 10 --hours 6 EXIT 0
                   STDOUT "box -73\\.8,39\\.2,-73\\.6,39\\.4, depths <= 10 m, the first 6 h.*kept +8 times x 3 depths x 7 latitudes x [67] longitudes.*\\| uo \\| float .*\\| 1 x 4 x 21 x 21 \\|")
meander_cli_expect(NAME cli_bench_forecast_file_hycom_is_contiguous
                   ARGS bench forecast ${provider_dir}/hycom_navo.nc EXIT 0
                   STDOUT "\\| water_u \\| short \\| time 49, depth 4, lat 21, lon 21 \\| contiguous \\| none \\|.*verdict +not chunked")
# Bad arguments: exit 2 naming the option and why.
foreach(bad
    "box3|--box|-73.8,39.2,-73.6|--box: '-73\\.8,39\\.2,-73\\.6' has 3 numbers; expected four"
    "boxnan|--box|-73.8,nan,-73.6,39.4|--box: 'nan' in '-73\\.8,nan,-73\\.6,39\\.4' is not a finite number"
    "boxtrailing|--box|-73.8,39.2,-73.6,39.4,|--box: .* expected four"
    "boxlat|--box|-73.8,39.4,-73.6,39.2|--box: LAT0 > LAT1"
    "boxpole|--box|-73.8,-91,-73.6,39.2|--box: latitudes must lie in \\[-90, 90\\]"
    "boxoutside|--box|10,39.2,11,39.4|copernicus\\.nc: longitude: longitude box 10\\.\\.11 does not overlap"
    "depth|--depth-max|-1|--depth-max: '-1' is not a depth"
    "depthtext|--depth-max|deep|--depth-max: 'deep' is not a depth"
    "hours|--hours|0|--hours: '0' is not a duration"
    "hoursinf|--hours|inf|--hours: 'inf' is not a duration"
    "quick|--quick||--quick is for the synthetic benchmark")
  string(REPLACE "|" ";" parts "${bad}")
  list(GET parts 0 name)
  list(GET parts 1 option)
  list(GET parts 2 value)
  list(GET parts 3 message)
  if(value STREQUAL "")
    set(args bench forecast ${cop} ${option})
  else()
    set(args bench forecast ${cop} ${option} ${value})
  endif()
  meander_cli_expect(NAME cli_bench_forecast_file_bad_${name} ARGS ${args} EXIT 2
                     STDERR "meander: bench forecast: .*${message}")
  set_tests_properties(cli_bench_forecast_file_bad_${name} PROPERTIES FIXTURES_REQUIRED provider_files)
endforeach()
set_tests_properties(cli_bench_forecast_file cli_bench_forecast_file_subset cli_bench_forecast_file_hycom_is_contiguous
                     PROPERTIES FIXTURES_REQUIRED provider_files)
