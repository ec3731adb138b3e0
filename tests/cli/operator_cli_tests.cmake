# The operator interface of `meander` (issue 10): UTC and lon/lat in a geographic mission's
# summary, scan and route.csv; --start, --depart and --window in a pilot's terms; `meander help`;
# the generated man page and bash completion. Included from tests/CMakeLists.txt after
# cli_tests.cmake (its meander_cli_expect and the nj_shelf_hycom fixture).
set(nj ${PROJECT_SOURCE_DIR}/config/examples/nj_shelf_hycom.yaml)

# The summary speaks UTC, hours, km and m/s, lists the dive bands and the legs per band.
set(out ${MEANDER_CLI_BINARY_DIR}/out_operator_summary)
meander_cli_expect(NAME cli_plan_geographic_summary_speaks_utc_hours_and_bands
                   ARGS plan --config ${nj} --out ${out} --quiet
                   EXIT 0
                   STDOUT "dive bands +0-15 m, 0-30 m, 0-60 m.*vehicle +0\\.30 m/s.*spacing 2\\.0 km.*from +\\(lon -74\\.15000, lat 39\\.45000\\).*departing +2024-06-01T06:00:00Z.*arrival +2024-06-0[0-9]T[0-9:]+Z \\.\\. 2024-06-0[0-9]T[0-9:]+Z.*travel time +[0-9.]+ h \\([0-9.]+ d\\) \\.\\. [0-9.]+ h.*legs +0-15 m [0-9]+ legs?, 0-30 m [0-9]+ legs?, 0-60 m [0-9]+ legs?"
                   CLEAN_DIR ${out}
                   FILES ${out}/route.csv)
set_tests_properties(cli_plan_geographic_summary_speaks_utc_hours_and_bands PROPERTIES
                     FIXTURES_SETUP operator_summary)
# route.csv: lon, lat, the UTC interval, hours and the band of every leg.
add_test(NAME cli_route_csv_is_lon_lat_utc_and_band
         COMMAND sh -c "head -n1 \"$1\" | grep -qx 'index,lon,lat,utc_min,utc_max,hours_min,hours_max,dive_band,hold_h,x_m,y_m' && sed -n 2p \"$1\" | grep -q '^0,-74.150000,39.450000,2024-06-01T06:00:00Z,2024-06-01T06:00:00Z,0.000,0.000,,,' && sed -n 3p \"$1\" | grep -Eq '^1,-7[34]\\.[0-9]{6},39\\.[0-9]{6},2024-06-01T[0-9:]{8}Z,2024-06-01T[0-9:]{8}Z,[0-9.]+,[0-9.]+,0-(15|30|60) m,' && tail -n1 \"$1\" | grep -q ',-73.350000,39.300000,'" sh ${out}/route.csv)
set_tests_properties(cli_route_csv_is_lon_lat_utc_and_band PROPERTIES FIXTURES_REQUIRED operator_summary LABELS cli)

# --start and --depart replace the mission's; every check of the mission applies to them.
meander_cli_expect(NAME cli_plan_start_and_depart_override_the_mission
                   ARGS plan --config ${nj} --out ${MEANDER_CLI_BINARY_DIR}/out_override --quiet
                        --start -74.0,39.4 --depart 2024-06-01T12:00:00Z
                   EXIT 0
                   STDOUT "from +\\(lon -74\\.00000, lat 39\\.40000\\) \\(--start\\).*departing +2024-06-01T12:00:00Z \\(--depart\\).*status +found"
                   CLEAN_DIR ${MEANDER_CLI_BINARY_DIR}/out_override)
meander_cli_expect(NAME cli_plan_start_outside_the_domain_names_the_option
                   ARGS plan --config ${nj} --out ${MEANDER_CLI_BINARY_DIR}/out_override_bad --start -75.5,39
                   EXIT 2
                   STDERR "--start: -75\\.5,39: \\(lon -75\\.5, lat 39\\) lies outside the domain .*nj_shelf_hycom\\.yaml")
meander_cli_expect(NAME cli_plan_start_that_is_not_lon_lat
                   ARGS plan --config ${nj} --out ${MEANDER_CLI_BINARY_DIR}/out_override_bad --start abc
                   EXIT 2
                   STDERR "--start: 'abc' is not LON,LAT")
meander_cli_expect(NAME cli_plan_depart_that_is_not_a_time
                   ARGS plan --config ${nj} --out ${MEANDER_CLI_BINARY_DIR}/out_override_bad --depart yesterday
                   EXIT 2
                   STDERR "--depart: yesterday: must be a UTC time in ISO 8601")
meander_cli_expect(NAME cli_plan_depart_past_the_forecast_says_it_came_from_the_option
                   ARGS plan --config ${nj} --out ${MEANDER_CLI_BINARY_DIR}/out_override_bad --depart 2030-01-01T00:00:00Z
                   EXIT 2
                   STDERR "departure_time: 2030-01-01T00:00:00Z .*\\(the departure 2030-01-01T00:00:00Z came from --depart\\)")
meander_cli_expect(NAME cli_plan_planar_depart_is_a_number
                   ARGS plan --out ${MEANDER_CLI_BINARY_DIR}/out_override_bad --depart 2024-06-01T00:00:00Z
                   EXIT 2
                   STDERR "--depart: '2024-06-01T00:00:00Z' is not a time: <embedded default mission> is a planar mission")

# scan: the window in UTC or offsets, the table and optimum in UTC and hours, scan.csv with UTC.
set(out ${MEANDER_CLI_BINARY_DIR}/out_operator_scan)
meander_cli_expect(NAME cli_scan_geographic_window_and_table_in_utc
                   ARGS scan --config ${nj} --window 2024-06-01T06:00:00Z +6h --steps 2 --quiet --out ${out}
                   EXIT 0
                   STDOUT "window 2024-06-01T06:00:00Z \\.\\. 2024-06-01T12:00:00Z, 2 steps.*departure \\(UTC\\).*2024-06-01T06:00:00Z +found +2024-06-0[0-9]T[0-9:]+Z \\.\\. .*<- optimum.*optimum: depart 2024-06-01T[0-9:]+Z, worst-case travel time [0-9.]+ h"
                   CLEAN_DIR ${out}
                   FILES ${out}/scan.csv ${out}/scan.svg)
# scan.csv carries, per departure, the graph route's worst case beside the refined one (issue 14).
set(out ${MEANDER_CLI_BINARY_DIR}/out_scan_graph_columns)
meander_cli_expect(NAME cli_scan_csv_has_the_graph_columns
                   ARGS scan --window 0 2 --steps 3 --quiet --out ${out}
                   EXIT 0
                   STDOUT "refined +the graph route of the optimum took [0-9.]+ worst case"
                   CLEAN_DIR ${out}
                   FILES ${out}/scan.csv)
set_tests_properties(cli_scan_csv_has_the_graph_columns PROPERTIES FIXTURES_SETUP scan_graph_columns)
find_program(meander_operator_python NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT meander_operator_python)
  find_program(meander_operator_python NAMES python3)
endif()
if(meander_operator_python)
  add_test(NAME cli_scan_csv_graph_columns_are_consistent
           COMMAND ${meander_operator_python} ${MEANDER_CLI_SOURCE_DIR}/check_scan_csv.py
                   ${out}/scan.csv 3)
  set_tests_properties(cli_scan_csv_graph_columns_are_consistent PROPERTIES
                       FIXTURES_REQUIRED scan_graph_columns LABELS cli)
else()
  message(STATUS "tests/cli: no python3; the scan.csv column check is not registered")
endif()
meander_cli_expect(NAME cli_scan_window_that_is_no_time
                   ARGS scan --config ${nj} --window 2024-06-01T06:00:00Z tomorrow
                   EXIT 2
                   STDERR "--window: 'tomorrow' is neither a UTC time")
meander_cli_expect(NAME cli_scan_without_a_window_says_it_runs_one_departure
                   ARGS scan --quiet
                   EXIT 0
                   STDOUT "one departure at 0 \\(no window: give --window T0 T1 or scan\\.window\\)")

# help: the commands, a command's options and the exit codes.
meander_cli_expect(NAME cli_help_lists_the_commands_and_exit_codes
                   ARGS help
                   EXIT 0
                   STDOUT "Subcommands:.*plan.*scan.*daemon.*Exit codes:.*2  bad input.*3  no route")
meander_cli_expect(NAME cli_help_of_a_command
                   ARGS help plan
                   EXIT 0
                   STDOUT "Usage: meander plan.*--start.*--depart.*--quiet")
meander_cli_expect(NAME cli_help_of_no_such_command
                   ARGS help nope
                   EXIT 2
                   STDERR "help: no command 'nope'")

# The man page and the bash completion, generated from the help.
find_program(MEANDER_CLI_BASH bash)
if(MEANDER_CLI_BASH)
  add_test(NAME cli_man_page_and_completion_match_the_help
           COMMAND ${MEANDER_CLI_BASH} ${MEANDER_CLI_SOURCE_DIR}/manpage_completion.sh $<TARGET_FILE:meander>
                   ${MEANDER_CLI_BINARY_DIR}/manpage ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_man_page_and_completion_match_the_help PROPERTIES LABELS cli TIMEOUT 60)
endif()
