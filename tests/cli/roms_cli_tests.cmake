# A geographic mission over a ROMS-layout forecast through `meander plan` (issue 11), included
# from tests/CMakeLists.txt after cli_tests.cmake (its meander_cli_expect) and after the
# roms_tests block (meander_roms_python). tests/data/write_roms_forecast.py (python3-netcdf4 and
# numpy) writes a rotated (30 degree), staggered, s-coordinate file with an island; the mission
# must plan (exit 0), and tests/cli/check_roms_route.py re-flies the route through the analytic
# current the file samples: every waypoint's re-flown arrival must lie inside the route's
# [t_min, t_max]. Without such a python these tests are not registered.

if(NOT TARGET meander)
  return()
endif()
if(NOT meander_roms_python)
  message(STATUS "tests/cli: no /usr/bin/python3 with netCDF4 and numpy; ROMS CLI tests not registered")
  return()
endif()

set(roms_dir ${MEANDER_CLI_BINARY_DIR}/roms)
file(MAKE_DIRECTORY ${roms_dir})
add_test(NAME cli_roms_write_forecast
         COMMAND ${meander_roms_python} ${PROJECT_SOURCE_DIR}/tests/data/write_roms_forecast.py
                 ${roms_dir}/roms.nc)
set_tests_properties(cli_roms_write_forecast PROPERTIES FIXTURES_SETUP roms_file LABELS cli)

# From (73.8 W, 39.76 N) to (73.3 W, 39.9 N), 45 km, across a 6 km island; the east of the box
# lies outside the rotated ROMS grid (no data: land). Two dive bands, both above every floor
# (60 m at least) by more than the 10 m altimeter margin.
file(WRITE ${roms_dir}/mission.yaml
     "field:\n"
     "  kind: forecast\n"
     "  files: [roms.nc]\n"
     "  dive_profiles: [[0, 15], [0, 40]]\n"
     "vehicle:     { speed: 0.3 }\n"
     "uncertainty: { current: 0.1, speed: 0.05 }\n"
     "domain:      { lon: [-74.0, -73.2], lat: [39.55, 40.05] }\n"
     "graph:       { spacing: 2000, connectivity: 16 }\n"
     "search:      { algorithm: RZA*TVE, dphi_max_deg: 30 }\n"
     "cost:        { max_substep_time_fraction: 2 }\n"
     "robust:      { start_time_spacing_fraction: 2 }\n"
     "mission:\n"
     "  start: { lon: -73.8, lat: 39.76 }\n"
     "  goal:  { lon: -73.3, lat: 39.9 }\n"
     "  departure_time: \"2024-06-01T06:00:00Z\"\n")

meander_cli_expect(NAME cli_plan_over_a_roms_forecast
                   ARGS plan --config ${roms_dir}/mission.yaml --out ${roms_dir}/out
                   EXIT 0
                   STDOUT "field +gridded forecast .*status +found.*arrival +2024-06-0"
                   CLEAN_DIR ${roms_dir}/out
                   FILES ${roms_dir}/out/route.json ${roms_dir}/out/goto_l10.ma)
set_tests_properties(cli_plan_over_a_roms_forecast PROPERTIES FIXTURES_REQUIRED roms_file
                     FIXTURES_SETUP roms_route)

add_test(NAME cli_roms_route_reflown_through_the_analytic_field_lands_inside_its_interval
         COMMAND ${meander_roms_python} ${PROJECT_SOURCE_DIR}/tests/cli/check_roms_route.py
                 ${roms_dir}/out/route.json 0.3)
set_tests_properties(cli_roms_route_reflown_through_the_analytic_field_lands_inside_its_interval
                     PROPERTIES FIXTURES_REQUIRED "roms_file;roms_route" LABELS cli)
