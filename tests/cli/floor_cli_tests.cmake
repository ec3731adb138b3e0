# Dive profiles to the floor through `meander plan` (issue 9, case 4), included from
# tests/CMakeLists.txt after cli_tests.cmake (its meander_cli_expect). A HYCOM-like shelf file is
# written by python3-netcdf4 (tests/data/write_shelf_forecast.py, independent of Meander's own
# writer): the floor deepens from 20 m to 200 m, every level below it is fill. A mission with the
# single profile [0, 1000] must plan across it; before to-the-floor profiles its start was
# refused as land "in every dive profile". scripts/setup.sh installs python3-netcdf4; without a
# python3 that imports netCDF4 these tests are not registered (and configure says so).

if(NOT TARGET meander)
  return()
endif()

set(meander_floor_python "")
foreach(candidate /usr/bin/python3 python3)
  unset(meander_floor_py CACHE)
  find_program(meander_floor_py NAMES ${candidate})
  if(meander_floor_py)
    execute_process(COMMAND ${meander_floor_py} -c "import netCDF4" RESULT_VARIABLE rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(meander_floor_python ${meander_floor_py})
      break()
    endif()
  endif()
endforeach()
unset(meander_floor_py CACHE)
if(NOT meander_floor_python)
  message(STATUS "tests/cli: no python3 with netCDF4 (python3-netcdf4); to-the-floor CLI tests not registered")
  return()
endif()

set(floor_dir ${MEANDER_CLI_BINARY_DIR}/floor)
file(MAKE_DIRECTORY ${floor_dir})
add_test(NAME cli_floor_write_shelf_forecast
         COMMAND ${meander_floor_python} ${PROJECT_SOURCE_DIR}/tests/data/write_shelf_forecast.py
                 ${floor_dir}/shelf.nc)
set_tests_properties(cli_floor_write_shelf_forecast PROPERTIES FIXTURES_SETUP floor_shelf LABELS cli)

# mission_<name>.yaml: one [0, 1000] profile from the 38 m end of the shelf (-73.8) to its
# 146 m end (-73.2), plus `extra` in the field section.
function(meander_floor_mission name extra)
  file(WRITE ${floor_dir}/mission_${name}.yaml
       "field:\n"
       "  kind: forecast\n"
       "  files: [shelf.nc]\n"
       "  dive_profiles: [[0, 1000]]\n"
       "${extra}"
       "vehicle: { speed: 0.3 }\n"
       "domain:  { lon: [-73.9, -73.1], lat: [39.2, 39.8] }\n"
       "graph:   { spacing: 2000, connectivity: 16 }\n"
       "search:  { algorithm: A*TVE }\n"
       "mission:\n"
       "  start: { lon: -73.8, lat: 39.5 }\n"
       "  goal:  { lon: -73.2, lat: 39.5 }\n"
       "  departure_time: \"2024-06-01T02:00:00Z\"\n")
endfunction()
meander_floor_mission(plain "")
meander_floor_mission(too_shallow "  min_water_m: 500\n")
meander_floor_mission(bad_margin "  altimeter_margin_m: -1\n")

meander_cli_expect(NAME cli_plan_to_the_floor_on_a_shelf
                   ARGS plan --config ${floor_dir}/mission_plain.yaml --out ${floor_dir}/out_plain
                   EXIT 0
                   STDOUT "band 0-1000 m.*status +found.*arrival +2024-06-0"
                   CLEAN_DIR ${floor_dir}/out_plain
                   FILES ${floor_dir}/out_plain/route.json ${floor_dir}/out_plain/goto_l10.ma)
# Less water than min_water_m everywhere: the start is land in every profile, as before.
meander_cli_expect(NAME cli_plan_to_the_floor_refuses_too_little_water
                   ARGS plan --config ${floor_dir}/mission_too_shallow.yaml --out ${floor_dir}/out_too_shallow
                   EXIT 2
                   STDERR "mission_too_shallow\\.yaml: mission\\.start: lies on land")
meander_cli_expect(NAME cli_plan_rejects_a_negative_altimeter_margin
                   ARGS plan --config ${floor_dir}/mission_bad_margin.yaml --out ${floor_dir}/out_bad_margin
                   EXIT 2
                   STDERR "mission_bad_margin\\.yaml: field\\.altimeter_margin_m: must be >= 0 \\(got -1\\)")
set_tests_properties(cli_plan_to_the_floor_on_a_shelf cli_plan_to_the_floor_refuses_too_little_water
                     PROPERTIES FIXTURES_REQUIRED floor_shelf)
