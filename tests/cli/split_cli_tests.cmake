# Split u/v files and longitude seams through `meander plan` (issue 11, "split files and seams"),
# included from tests/CMakeLists.txt after cli_tests.cmake (its meander_cli_expect and the
# nj_shelf_* fixtures, whose outputs are the reference routes). Every file here is written by
# python3-netcdf4, independently of Meander's reader and writer:
# - tests/data/split_forecast_uv.py splits the build's example forecasts into a u-only and a
#   v-only file (Copernicus uo/vo, netCDF-4; HYCOM water_u/water_v, 64-bit offset, first cut in
#   two runs by tests/data/split_forecast_times.py). A mission on the split files must plan the
#   same route as on the joined file (tests/cli/compare_routes.py: route.json equal but for the
#   search's wall time; route.csv, goto_l10.ma, moos_points.txt byte for byte). A u-file alone is
#   refused naming it and the missing component.
# - tests/data/write_seam_forecast.py writes a 0..360 file across Greenwich and a -180..180 file
#   across the antimeridian, each with its seamless twin; a mission across each seam must plan,
#   and plan the twin's route.
# Without a /usr/bin/python3 that imports netCDF4 these tests are not registered.

if(NOT TARGET meander)
  return()
endif()
execute_process(COMMAND /usr/bin/python3 -c "import netCDF4, numpy" RESULT_VARIABLE meander_split_rc
                OUTPUT_QUIET ERROR_QUIET)
if(NOT meander_split_rc EQUAL 0)
  message(STATUS "tests/cli: no /usr/bin/python3 with netCDF4; split-file and seam CLI tests not registered")
  return()
endif()
set(py /usr/bin/python3)
set(split_dir ${MEANDER_CLI_BINARY_DIR}/split)
file(MAKE_DIRECTORY ${split_dir})
set(examples ${PROJECT_SOURCE_DIR}/config/examples)
set(data ${PROJECT_SOURCE_DIR}/tests/data)

# --- the files (one fixture, several writers) ----------------------------------------------------
add_test(NAME cli_split_write_copernicus_uv
         COMMAND ${py} ${data}/split_forecast_uv.py ${examples}/forecasts/nj_shelf_copernicus.nc
                 ${split_dir}/cop_u.nc ${split_dir}/cop_v.nc)
add_test(NAME cli_split_write_hycom_runs
         COMMAND ${CMAKE_COMMAND} -E chdir ${split_dir} sh -c
                 "${py} ${data}/split_forecast_times.py ${examples}/forecasts/nj_shelf_hycom.nc hy_a.nc 0 40 && ${py} ${data}/split_forecast_times.py ${examples}/forecasts/nj_shelf_hycom.nc hy_b.nc 30 121 && ${py} ${data}/split_forecast_uv.py hy_a.nc hy_a_u.nc hy_a_v.nc && ${py} ${data}/split_forecast_uv.py hy_b.nc hy_b_u.nc hy_b_v.nc")
foreach(kind greenwich antimeridian)
  add_test(NAME cli_split_write_${kind}_seam
           COMMAND ${py} ${data}/write_seam_forecast.py ${kind} ${split_dir}/${kind}_seam.nc
                   ${split_dir}/${kind}_plain.nc)
  set_tests_properties(cli_split_write_${kind}_seam PROPERTIES FIXTURES_SETUP split_files LABELS "cli;forecast")
endforeach()
set_tests_properties(cli_split_write_copernicus_uv cli_split_write_hycom_runs PROPERTIES
                     FIXTURES_SETUP split_files REQUIRED_FILES
                     "${examples}/forecasts/nj_shelf_copernicus.nc;${examples}/forecasts/nj_shelf_hycom.nc"
                     LABELS "cli;forecast")

# --- u and v in separate files plan the joined file's route ------------------------------------
# split_mission(<name> <example layout> <files, comma separated>)
function(split_mission name layout files)
  file(READ ${examples}/nj_shelf_${layout}.yaml text)
  string(REPLACE "files: [forecasts/nj_shelf_${layout}.nc]" "files: [${files}]" text "${text}")
  file(WRITE ${split_dir}/${name}.yaml "${text}")
endfunction()
split_mission(copernicus_uv copernicus "cop_v.nc, cop_u.nc")
split_mission(hycom_uv_runs hycom "hy_b_v.nc, hy_a_u.nc, hy_b_u.nc, hy_a_v.nc")
split_mission(copernicus_u_alone copernicus "cop_u.nc")

foreach(case copernicus_uv hycom_uv_runs)
  string(REGEX MATCH "^[a-z]+" layout ${case})
  meander_cli_expect(NAME cli_plan_split_${case}
                     ARGS plan --config ${split_dir}/${case}.yaml --out ${split_dir}/out_${case}
                     EXIT 0
                     STDOUT "status +found"
                     CLEAN_DIR ${split_dir}/out_${case}
                     FILES ${split_dir}/out_${case}/route.json)
  set_tests_properties(cli_plan_split_${case} PROPERTIES FIXTURES_REQUIRED split_files
                       FIXTURES_SETUP split_route_${case} LABELS "cli;forecast")
  add_test(NAME cli_plan_split_${case}_plans_the_joined_files_route
           COMMAND ${py} ${PROJECT_SOURCE_DIR}/tests/cli/compare_routes.py
                   ${split_dir}/out_${case} ${MEANDER_CLI_BINARY_DIR}/out_nj_shelf_${layout})
  set_tests_properties(cli_plan_split_${case}_plans_the_joined_files_route PROPERTIES
                       FIXTURES_REQUIRED "split_route_${case};nj_shelf_${layout}" LABELS "cli;forecast")
endforeach()

meander_cli_expect(NAME cli_plan_split_u_file_alone_is_refused
                   ARGS plan --config ${split_dir}/copernicus_u_alone.yaml --out ${split_dir}/out_u_alone
                   EXIT 2
                   STDERR "cop_u\\.nc: northward velocity: no variable found.*this file holds only the eastward velocity \\('uo'\\) and no other file of the series holds the northward velocity")
set_tests_properties(cli_plan_split_u_file_alone_is_refused PROPERTIES FIXTURES_REQUIRED split_files
                     LABELS "cli;forecast")

# --- missions across a longitude seam ----------------------------------------------------------
# Greenwich: 0..360 file 350 .. 10 E; from 0.4 W to 0.4 E (the start written in 0..360).
# Antimeridian: -180..180 file 170 E .. 170 W; from 179.6 E to 179.6 W (the goal written so).
function(seam_mission kind file lon_lo lon_hi start goal)
  file(WRITE ${split_dir}/${kind}_${file}.yaml
       "field:\n"
       "  kind: forecast\n"
       "  files: [${kind}_${file}.nc]\n"
       "  dive_profiles: [[0, 10]]\n"
       "vehicle: { speed: 0.5 }\n"
       "domain:  { lon: [${lon_lo}, ${lon_hi}], lat: [50.2, 50.8] }\n"
       "graph:   { spacing: 2000, connectivity: 16 }\n"
       "search:  { algorithm: A*TVE }\n"
       "mission:\n"
       "  start: { lon: ${start}, lat: 50.45 }\n"
       "  goal:  { lon: ${goal}, lat: 50.55 }\n"
       "  departure_time: \"2024-06-01T02:00:00Z\"\n")
endfunction()
foreach(file seam plain)
  seam_mission(greenwich ${file} -0.6 0.6 359.6 0.4)
  seam_mission(antimeridian ${file} 179.4 180.6 179.6 -179.6)
endforeach()
foreach(kind greenwich antimeridian)
  foreach(file seam plain)
    meander_cli_expect(NAME cli_plan_across_the_${kind}_${file}
                       ARGS plan --config ${split_dir}/${kind}_${file}.yaml --out ${split_dir}/out_${kind}_${file}
                       EXIT 0
                       STDOUT "status +found.*arrival +2024-06-0"
                       CLEAN_DIR ${split_dir}/out_${kind}_${file}
                       FILES ${split_dir}/out_${kind}_${file}/route.json ${split_dir}/out_${kind}_${file}/goto_l10.ma)
    set_tests_properties(cli_plan_across_the_${kind}_${file} PROPERTIES FIXTURES_REQUIRED split_files
                         FIXTURES_SETUP seam_route_${kind}_${file} LABELS "cli;forecast")
  endforeach()
  add_test(NAME cli_plan_across_the_${kind}_seam_plans_the_seamless_files_route
           COMMAND ${py} ${PROJECT_SOURCE_DIR}/tests/cli/compare_routes.py
                   ${split_dir}/out_${kind}_seam ${split_dir}/out_${kind}_plain)
  set_tests_properties(cli_plan_across_the_${kind}_seam_plans_the_seamless_files_route PROPERTIES
                       FIXTURES_REQUIRED "seam_route_${kind}_seam;seam_route_${kind}_plain"
                       LABELS "cli;forecast")
endforeach()
