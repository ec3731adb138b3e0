# Command-line tests of the `meander` executable, included from tests/CMakeLists.txt.
#
# Bad input: every fixture in bad/ is registered twice, once with WILL_FAIL (CTest's own check:
# any nonzero exit) and once through expect_exit.cmake, which demands exit code 2 exactly and a
# stderr naming the file and the key at fault. Good input: the example config round trip, the
# shipped examples and a mission without a route (exit 3). Every planning case uses a grid small
# enough that each test takes well under a second.

if(NOT TARGET meander)
  message(STATUS "tests/cli: no meander target; command-line tests not registered")
  return()
endif()

set(MEANDER_CLI_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR})
set(MEANDER_CLI_BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/cli)
set(MEANDER_CLI_EXPECT ${MEANDER_CLI_SOURCE_DIR}/expect_exit.cmake)
file(MAKE_DIRECTORY ${MEANDER_CLI_BINARY_DIR})

# meander_cli_expect(NAME <test> ARGS <arg>... EXIT <code> [STDERR <regex>] [STDOUT <regex>]
#                    [STDOUT_FILE <path>] [CLEAN_DIR <dir>] [FILES <path>...])
# Registers a test that runs `meander <args>` through expect_exit.cmake.
function(meander_cli_expect)
  cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;EXIT;STDERR;STDOUT;STDOUT_FILE;CLEAN_DIR"
                        "ARGS;FILES")
  list(JOIN arg_ARGS "|" joined_args)
  list(JOIN arg_FILES "|" joined_files)
  set(command ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:meander>" "-DARGS=${joined_args}"
              "-DEXPECT_EXIT=${arg_EXIT}")
  if(DEFINED arg_STDERR)
    list(APPEND command "-DSTDERR_REGEX=${arg_STDERR}")
  endif()
  if(DEFINED arg_STDOUT)
    list(APPEND command "-DSTDOUT_REGEX=${arg_STDOUT}")
  endif()
  if(DEFINED arg_STDOUT_FILE)
    list(APPEND command "-DSTDOUT_FILE=${arg_STDOUT_FILE}")
  endif()
  if(DEFINED arg_CLEAN_DIR)
    list(APPEND command "-DCLEAN_DIR=${arg_CLEAN_DIR}")
  endif()
  if(joined_files)
    list(APPEND command "-DEXPECT_FILES=${joined_files}")
  endif()
  list(APPEND command -P ${MEANDER_CLI_EXPECT})
  add_test(NAME ${arg_NAME} COMMAND ${command})
  set_tests_properties(${arg_NAME} PROPERTIES TIMEOUT 120 LABELS cli)
endfunction()

# --- bad input: exit 2, "<file>: <key>: <reason>" on stderr ----------------------------------
# Each entry: fixture name (bad/<name>.yaml), then the regex stderr must match after the file.
set(meander_cli_bad_fixtures
  "unknown_key" "vehicle\\.sped: unknown key"
  "bad_connectivity" "graph\\.connectivity: must be 8, 16 or 32 \\(got 12\\)"
  "string_for_number" "vehicle\\.speed: must be a number \\(got 'fast'\\)"
  "start_outside_domain" "mission\\.start: \\[-1, -3\\] lies outside the domain"
  "syntax_error" "YAML syntax error at line [0-9]+"
  "unclosed_flow" "YAML syntax error at line 5, column 10: end of map flow not found: the '\\{' opened here is never closed \\(the parser gave up at line 6"
  "speed_in_cm_per_s" "vehicle\\.speed: 30 m/s is no glider speed \\(gliders fly 0\\.1-1\\.5 m/s.*. 0\\.3 m/s, given in cm/s\\?"
  "relative_uncertainty_percent" "uncertainty\\.current: 20 is relative \\(a fraction of the local current, current_mode relative\\): 0\\.2 for 20 %\\?"
  "wrong_field_kind_key" "field\\.B0: not a key of field kind uniform"
  "start_on_land" "mission\\.start: .*land"
  "start_in_keep_out" "mission\\.start: \\[1, -3\\] lies in the keep-out zone 'range' \\(graph\\.keep_out\\[0\\]\\), closed at the departure"
  "keep_out_lengths" "graph\\.keep_out\\[0\\]\\.y: must have as many points as x \\(4, got 3\\)"
  "refine_not_boolean" "search\\.refine: must be true or false \\(got 'maybe'\\)"
)
list(LENGTH meander_cli_bad_fixtures n)
math(EXPR last "${n} - 1")
foreach(i RANGE 0 ${last} 2)
  math(EXPR j "${i} + 1")
  list(GET meander_cli_bad_fixtures ${i} fixture)
  list(GET meander_cli_bad_fixtures ${j} regex)
  set(config ${MEANDER_CLI_SOURCE_DIR}/bad/${fixture}.yaml)
  set(out ${MEANDER_CLI_BINARY_DIR}/out_${fixture})

  add_test(NAME cli_plan_rejects_${fixture}
           COMMAND $<TARGET_FILE:meander> plan --config ${config} --out ${out})
  set_tests_properties(cli_plan_rejects_${fixture} PROPERTIES WILL_FAIL TRUE TIMEOUT 60 LABELS cli)

  meander_cli_expect(NAME cli_plan_exits_2_and_names_the_key_for_${fixture}
                     ARGS plan --config ${config} --out ${out}
                     EXIT 2
                     STDERR "bad/${fixture}\\.yaml: ${regex}")
endforeach()

meander_cli_expect(NAME cli_plan_exits_2_for_a_missing_config_file
                   ARGS plan --config ${MEANDER_CLI_SOURCE_DIR}/bad/does_not_exist.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_missing
                   EXIT 2
                   STDERR "does_not_exist\\.yaml: cannot read the configuration")

# --- the example config: printed, then planned ----------------------------------------------
meander_cli_expect(NAME cli_plan_example_config_prints_a_commented_config
                   ARGS plan --example-config
                   EXIT 0
                   STDOUT "field:.*kind: meandering_jet.*mission:"
                   STDOUT_FILE ${MEANDER_CLI_BINARY_DIR}/example_config.yaml)
set_tests_properties(cli_plan_example_config_prints_a_commented_config
                     PROPERTIES FIXTURES_SETUP meander_example_config)

meander_cli_expect(NAME cli_plan_accepts_the_printed_example_config
                   ARGS plan --config ${MEANDER_CLI_BINARY_DIR}/example_config.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_example
                   EXIT 0
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_example
                   FILES ${MEANDER_CLI_BINARY_DIR}/out_example/route.json
                         ${MEANDER_CLI_BINARY_DIR}/out_example/route.csv
                         ${MEANDER_CLI_BINARY_DIR}/out_example/plot.svg)
set_tests_properties(cli_plan_accepts_the_printed_example_config
                     PROPERTIES FIXTURES_REQUIRED meander_example_config)

# --- good input --------------------------------------------------------------------------------
meander_cli_expect(NAME cli_plan_routes_around_land_in_the_uniform_example
                   ARGS plan --config ${PROJECT_SOURCE_DIR}/config/examples/uniform_with_land.yaml
                        --algorithm ZA*TVE --out ${MEANDER_CLI_BINARY_DIR}/out_uniform_with_land
                   EXIT 0
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_uniform_with_land
                   FILES ${MEANDER_CLI_BINARY_DIR}/out_uniform_with_land/route.json)

meander_cli_expect(NAME cli_plan_finds_a_robust_route_in_the_jet_sp1_example
                   ARGS plan --config ${PROJECT_SOURCE_DIR}/config/examples/jet_sp1.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1
                   EXIT 0
                   STDOUT "status +found"
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1
                   FILES ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1/route.json)

# search.refine (default true): the summary gives the refined arrival beside the graph route's.
meander_cli_expect(NAME cli_plan_reports_the_refined_arrival_in_the_jet_sp1_example
                   ARGS plan --config ${PROJECT_SOURCE_DIR}/config/examples/jet_sp1.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1_refined
                   EXIT 0
                   STDOUT "refined +arrival [0-9.]+ \\(worst case; graph route [0-9.]+, [0-9.]+ % earlier; [0-9]+ waypoints; [0-9.]+ s\\)"
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1_refined
                   FILES ${MEANDER_CLI_BINARY_DIR}/out_jet_sp1_refined/route.json)

meander_cli_expect(NAME cli_plan_exits_3_when_land_walls_off_the_goal
                   ARGS plan --config ${MEANDER_CLI_SOURCE_DIR}/no_route.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_no_route
                   EXIT 3)

# --- the default mission, algorithm override, departure scan -----------------------------------
meander_cli_expect(NAME cli_plan_default_mission_finds_the_robust_route
                   ARGS plan --out ${MEANDER_CLI_BINARY_DIR}/out_default
                   EXIT 0
                   STDOUT "algorithm +RZA\\*TVE.*status +found.*arrival +\\[11\\.[0-9]+, 12\\.[0-9]+\\]"
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_default
                   FILES ${MEANDER_CLI_BINARY_DIR}/out_default/route.json
                         ${MEANDER_CLI_BINARY_DIR}/out_default/route.csv
                         ${MEANDER_CLI_BINARY_DIR}/out_default/plot.svg)

meander_cli_expect(NAME cli_plan_rejects_an_unknown_algorithm
                   ARGS plan --algorithm dijkstra --out ${MEANDER_CLI_BINARY_DIR}/out_bad_algo
                   EXIT 2
                   STDERR "--algorithm: unknown algorithm 'dijkstra'")

meander_cli_expect(NAME cli_scan_prints_the_curve_and_the_optimum
                   ARGS scan --algorithm ZA*TVE --window 0 4 --steps 3
                   EXIT 0
                   STDOUT "departure.*<- optimum.*optimum: depart [0-9.]+, worst-case travel time [0-9.]+")

meander_cli_expect(NAME cli_scan_rejects_a_reversed_window
                   ARGS scan --window 5 1
                   EXIT 2
                   STDERR "--window")

# --- forecast missions (the example forecasts are written by the build: example_forecasts) -----
meander_cli_expect(NAME cli_plan_rejects_a_forecast_file_that_is_not_netcdf
                   ARGS plan --config ${MEANDER_CLI_SOURCE_DIR}/bad/corrupt_forecast.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_corrupt
                   EXIT 2
                   STDERR "corrupt\\.nc: ")

foreach(layout hycom copernicus)
  set(out ${MEANDER_CLI_BINARY_DIR}/out_nj_shelf_${layout})
  meander_cli_expect(NAME cli_plan_nj_shelf_${layout}_writes_the_operator_outputs
                     ARGS plan --config ${PROJECT_SOURCE_DIR}/config/examples/nj_shelf_${layout}.yaml
                          --out ${out}
                     EXIT 0
                     STDOUT "status +found.*arrival +2024-06-0[0-9]T[0-9:]+Z \\.\\. 2024-06-0.*travel time +[0-9.]+ h"
                     CLEAN_DIR ${out}
                     FILES ${out}/route.json ${out}/route.csv ${out}/plot.svg ${out}/route.geojson
                           ${out}/goto_l10.ma ${out}/moos_points.txt)
  set_tests_properties(cli_plan_nj_shelf_${layout}_writes_the_operator_outputs
                       PROPERTIES FIXTURES_SETUP nj_shelf_${layout})
endforeach()

# Keep-out zones: a GeoJSON wind lease with a buffer and a timed exercise area; the plot draws
# both, named.
set(out ${MEANDER_CLI_BINARY_DIR}/out_nj_shelf_keep_out)
meander_cli_expect(NAME cli_plan_nj_shelf_keep_out_routes_around_the_zones
                   ARGS plan --config ${PROJECT_SOURCE_DIR}/config/examples/nj_shelf_keep_out.yaml
                        --out ${out}
                   EXIT 0
                   STDOUT "status +found.*arrival +2024-06-0[0-9]T[0-9:]+Z \\.\\. 2024-06-0.*travel time +[0-9.]+ h"
                   CLEAN_DIR ${out}
                   FILES ${out}/route.json ${out}/plot.svg ${out}/route.geojson ${out}/goto_l10.ma
                         ${out}/moos_points.txt)
set_tests_properties(cli_plan_nj_shelf_keep_out_routes_around_the_zones
                     PROPERTIES FIXTURES_SETUP nj_shelf_keep_out)
add_test(NAME cli_plan_nj_shelf_keep_out_plot_draws_the_zones
         COMMAND sh -c "grep -q 'id=\"keep-out\"' \"$1\" && grep -q 'Wind lease (illustrative) (+1000 m buffer)' \"$1\" && grep -q 'Exercise area' \"$1\" && grep -q 'keep-out zone' \"$1\"" sh ${out}/plot.svg)
set_tests_properties(cli_plan_nj_shelf_keep_out_plot_draws_the_zones PROPERTIES
                     FIXTURES_REQUIRED nj_shelf_keep_out LABELS cli)

# A goto cap that cannot keep every leg clear of the zones is the configuration's fault: exit 2,
# naming the file and outputs.goto_max_waypoints.
meander_cli_expect(NAME cli_plan_goto_cap_too_small_exits_2_naming_the_key
                   ARGS plan --config ${MEANDER_CLI_SOURCE_DIR}/goto_cap_too_small.yaml
                        --out ${MEANDER_CLI_BINARY_DIR}/out_goto_cap
                   EXIT 2
                   STDERR "goto_cap_too_small\\.yaml: outputs\\.goto_max_waypoints 2: the goto list cannot keep every leg clear"
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_goto_cap)

# A GeoJSON reader opens the route (GDAL's ogrinfo, when installed).
find_program(MEANDER_OGRINFO ogrinfo)
if(MEANDER_OGRINFO)
  add_test(NAME cli_geojson_route_opens_in_ogrinfo
           COMMAND ${MEANDER_OGRINFO} -ro -al -so ${MEANDER_CLI_BINARY_DIR}/out_nj_shelf_hycom/route.geojson)
  set_tests_properties(cli_geojson_route_opens_in_ogrinfo PROPERTIES
                       FIXTURES_REQUIRED nj_shelf_hycom LABELS cli
                       PASS_REGULAR_EXPRESSION "using driver `GeoJSON' successful.*Feature Count: [1-9]")
endif()

meander_cli_expect(NAME cli_forecast_synth_rejects_an_unknown_layout
                   ARGS forecast synth --layout roms --out ${MEANDER_CLI_BINARY_DIR}/roms.nc
                   EXIT 2
                   STDERR "layout")

# Issue 10 (operator-grade interfaces): forecast coverage, the surface layer and forecast synth
# options, on a python-written file (tests/cli/sanity_cli_tests.cmake).
include(${MEANDER_CLI_SOURCE_DIR}/sanity_cli_tests.cmake)
