# Issue 10 (operator-grade interfaces) through `meander plan`, included from cli_tests.cmake (its
# meander_cli_expect). A Copernicus-Mediterranean-like file is written by python3-netcdf4
# (tests/cli/write_med_forecast.py, independent of Meander's own writer): first depth level
# 1.0182 m, hourly times 2025-03-10T00Z..2025-03-13T23Z. Cases: a departure a month after the
# forecast names the file's true coverage (it used to print [last, last)); holding the last
# slice is refused past field.hold_limit_h and, when allowed, reported in route.json's coverage
# block; a surface band [0, 100] plans on the 1.02 m first level and a too thin
# field.surface_layer_m is named. Without a python3 that imports netCDF4 these are not
# registered (configure says so).

meander_cli_expect(NAME cli_forecast_synth_refuses_a_grid_size_for_nj_shelf
                   ARGS forecast synth --kind nj-shelf --nlon 10 --out ${MEANDER_CLI_BINARY_DIR}/nj_nlon.nc
                   EXIT 2
                   STDERR "--nlon: only --kind jet takes a grid size")

set(meander_sanity_python "")
foreach(candidate /usr/bin/python3 python3)
  unset(meander_sanity_py CACHE)
  find_program(meander_sanity_py NAMES ${candidate})
  if(meander_sanity_py)
    execute_process(COMMAND ${meander_sanity_py} -c "import netCDF4" RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(meander_sanity_python ${meander_sanity_py})
      break()
    endif()
  endif()
endforeach()
unset(meander_sanity_py CACHE)
if(NOT meander_sanity_python)
  message(STATUS "tests/cli: no python3 with netCDF4 (python3-netcdf4); coverage CLI tests not registered")
  return()
endif()

set(sanity_dir ${MEANDER_CLI_BINARY_DIR}/sanity)
file(MAKE_DIRECTORY ${sanity_dir})
add_test(NAME cli_sanity_write_med_forecast
         COMMAND ${meander_sanity_python} ${MEANDER_CLI_SOURCE_DIR}/write_med_forecast.py
                 ${sanity_dir}/med.nc)
set_tests_properties(cli_sanity_write_med_forecast PROPERTIES FIXTURES_SETUP med_forecast LABELS cli)

# mission_<name>.yaml: a surface band across the Ligurian box at 0.3 m/s, departing `depart`,
# with `extra` in the field section.
function(meander_sanity_mission name depart extra)
  file(WRITE ${sanity_dir}/mission_${name}.yaml
       "field:\n"
       "  kind: forecast\n"
       "  files: [med.nc]\n"
       "  dive_profiles: [[0, 100]]\n"
       "${extra}"
       "vehicle: { speed: 0.3 }\n"
       "domain:  { lon: [8.1, 8.9], lat: [43.1, 43.7] }\n"
       "graph:   { spacing: 2000, connectivity: 16 }\n"
       "search:  { algorithm: A*TVE }\n"
       "mission:\n"
       "  start: { lon: 8.2, lat: 43.4 }\n"
       "  goal:  { lon: 8.8, lat: 43.4 }\n"
       "  departure_time: \"${depart}\"\n")
endfunction()
meander_sanity_mission(late "2025-04-13T00:00:00Z" "")
meander_sanity_mission(late_hold "2025-04-13T00:00:00Z" "  hold_last_slice: true\n")
meander_sanity_mission(late_hold_allowed "2025-04-13T00:00:00Z" "  hold_last_slice: true\n  hold_limit_h: 1000\n")
meander_sanity_mission(surface "2025-03-11T00:00:00Z" "")
meander_sanity_mission(thin_surface "2025-03-11T00:00:00Z" "  surface_layer_m: 0.5\n")

meander_cli_expect(NAME cli_plan_departure_after_the_forecast_names_its_true_coverage
                   ARGS plan --config ${sanity_dir}/mission_late.yaml --out ${sanity_dir}/out_late
                   EXIT 2
                   STDERR "mission_late\\.yaml: mission\\.departure_time: 2025-04-13T00:00:00Z is outside the forecast's times, 721\\.0 h after its last time 2025-03-13T23:00:00Z: [^ ]*med\\.nc covers \\[2025-03-10T00:00:00Z, 2025-03-13T23:00:00Z\\]")
meander_cli_expect(NAME cli_plan_holding_a_slice_a_month_old_is_refused
                   ARGS plan --config ${sanity_dir}/mission_late_hold.yaml --out ${sanity_dir}/out_late_hold
                   EXIT 2
                   STDERR "mission_late_hold\\.yaml: mission\\.departure_time: .*721\\.0 h after its last time.*field\\.hold_limit_h = 24 h: a slice that old is no forecast")
meander_cli_expect(NAME cli_plan_on_a_held_slice_plans_when_allowed
                   ARGS plan --config ${sanity_dir}/mission_late_hold_allowed.yaml --out ${sanity_dir}/out_late_hold_allowed
                   EXIT 0
                   STDOUT "status +found.*WARNING: the route leans on the forecast's last slice held [0-9.]+ h past its end \\(2025-03-13T23:00:00Z\\)"
                   STDERR "mission_late_hold_allowed\\.yaml: WARNING: the route leans on the forecast's last slice held"
                   CLEAN_DIR ${sanity_dir}/out_late_hold_allowed
                   FILES ${sanity_dir}/out_late_hold_allowed/route.json)
set_tests_properties(cli_plan_on_a_held_slice_plans_when_allowed PROPERTIES FIXTURES_SETUP med_held_route)
# route.json says how far the plan leans on the held slice.
add_test(NAME cli_plan_on_a_held_slice_says_so_in_route_json
         COMMAND ${meander_sanity_python} ${MEANDER_CLI_SOURCE_DIR}/check_route_coverage.py
                 ${sanity_dir}/out_late_hold_allowed/route.json 2025-03-13T23:00:00Z 721)
set_tests_properties(cli_plan_on_a_held_slice_says_so_in_route_json PROPERTIES
                     FIXTURES_REQUIRED med_held_route LABELS cli)
meander_cli_expect(NAME cli_plan_surface_band_on_a_first_level_at_1_m
                   ARGS plan --config ${sanity_dir}/mission_surface.yaml --out ${sanity_dir}/out_surface
                   EXIT 0
                   STDOUT "band 0-100 m.*status +found"
                   CLEAN_DIR ${sanity_dir}/out_surface
                   FILES ${sanity_dir}/out_surface/route.json)
meander_cli_expect(NAME cli_plan_surface_band_names_field_surface_layer_m
                   ARGS plan --config ${sanity_dir}/mission_thin_surface.yaml --out ${sanity_dir}/out_thin_surface
                   EXIT 2
                   STDERR "mission_thin_surface\\.yaml: field\\.dive_profiles\\[0\\]: starts at 0 m, above the forecast's first depth level 1\\.018[0-9]* m, which is deeper than field\\.surface_layer_m \\(0\\.5 m\\)")
set_tests_properties(cli_plan_departure_after_the_forecast_names_its_true_coverage
                     cli_plan_holding_a_slice_a_month_old_is_refused
                     cli_plan_on_a_held_slice_plans_when_allowed
                     cli_plan_surface_band_on_a_first_level_at_1_m
                     cli_plan_surface_band_names_field_surface_layer_m
                     PROPERTIES FIXTURES_REQUIRED med_forecast)
