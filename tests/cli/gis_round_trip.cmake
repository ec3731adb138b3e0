# One check of the GIS files of a planned geographic mission (tests/cli/gis_cli_tests.cmake), run
# by CTest as
#
#   cmake -DCHECK=<ogr2ogr|gdal_read|gpsbabel|xmllint> -DOUT=<folder meander wrote>
#         -DWORK=<scratch folder> -DTOOL=<the program, or ...-NOTFOUND> [-DOGRINFO=<ogrinfo>]
#         -P gis_round_trip.cmake
#
# A missing tool prints "SKIPPED: <tool> not found" (the test's SKIP_REGULAR_EXPRESSION), so the
# test is reported skipped, not failed. The expected counts come from route.json (route
# waypoints) and the goto list (num_waypoints, plus the start), not from the files under test.
cmake_minimum_required(VERSION 3.19)  # string(JSON)

foreach(required CHECK OUT WORK)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "gis_round_trip.cmake: -D${required}=... is required")
  endif()
endforeach()
if(NOT TOOL OR TOOL MATCHES "NOTFOUND$")
  message("SKIPPED: ${CHECK} not found")
  return()
endif()
if(CHECK MATCHES "^(ogr2ogr|gdal_read)$" AND (NOT OGRINFO OR OGRINFO MATCHES "NOTFOUND$"))
  message("SKIPPED: ogrinfo not found")
  return()
endif()

# --- what the plan holds -----------------------------------------------------------------------
file(READ "${OUT}/route.json" route_json)
string(JSON route_points LENGTH "${route_json}" waypoints)
file(GLOB goto_files "${OUT}/goto_l*.ma")
list(LENGTH goto_files n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "expected one goto list in ${OUT}, found ${n}")
endif()
file(READ "${goto_files}" goto_text)
if(NOT goto_text MATCHES "num_waypoints\\(nodim\\) ([0-9]+)")
  message(FATAL_ERROR "${goto_files}: no num_waypoints")
endif()
math(EXPR goto_points "${CMAKE_MATCH_1} + 1")  # the start is the GIS files' point 0
message(STATUS "route.json: ${route_points} waypoints; goto list: ${CMAKE_MATCH_1} waypoints + the start")
if(route_points LESS 2)
  message(FATAL_ERROR "route.json has ${route_points} waypoints")
endif()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# run(<out-var> <program> <arg>...): runs it, fails on a nonzero exit or an ERROR on stderr,
# returns stdout.
function(run out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "$ ${shown}\n  exit ${rc}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit code ${rc}: ${shown}\n${err}")
  endif()
  if(err MATCHES "ERROR|Misconversion")
    message(FATAL_ERROR "${shown} complained:\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()

# expect_layer(<file> <layer> <geometry regex> <count>): `ogrinfo -al -so` reports the layer
# with that geometry and feature count.
function(expect_layer file layer geometry count)
  run(info "${OGRINFO}" -ro -al -so "${file}")
  if(NOT info MATCHES "Layer name: ${layer}\n(([^L]|L[^a])*)")
    message(FATAL_ERROR "${file}: no layer '${layer}' in\n${info}")
  endif()
  set(block "${CMAKE_MATCH_1}")
  if(NOT block MATCHES "Geometry: ${geometry}\n")
    message(FATAL_ERROR "${file}: layer '${layer}' is not of geometry '${geometry}':\n${block}")
  endif()
  if(NOT block MATCHES "Feature Count: ([0-9]+)\n" OR NOT CMAKE_MATCH_1 EQUAL count)
    message(FATAL_ERROR "${file}: layer '${layer}' has ${CMAKE_MATCH_1} features, expected ${count}")
  endif()
  message(STATUS "${file}: layer '${layer}', ${geometry}, ${count} features")
endfunction()

# csv_rows(<out-var> <file> <layer> <fields> [<ogr2ogr option>...]): the layer's rows as
# "X,Y,<fields>" lines through GDAL (every coordinate and time parsed and printed by the same
# code), header dropped.
function(csv_rows out_var file layer fields)
  run(csv "${TOOL}" -f CSV -lco GEOMETRY=AS_XY -select "${fields}" ${ARGN} /vsistdout/ "${file}" "${layer}")
  string(REPLACE "\r" "" csv "${csv}")
  string(FIND "${csv}" "\n" eol)  # (REGEX REPLACE "^..." would strip every line)
  math(EXPR eol "${eol} + 1")
  string(SUBSTRING "${csv}" ${eol} -1 csv)
  set(${out_var} "${csv}" PARENT_SCOPE)
endfunction()

# expect_same(<what> <a> <b> <rows>): a and b are the same <rows> lines.
function(expect_same what a b rows)
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${what} differ:\n--- first\n${a}\n--- second\n${b}")
  endif()
  string(REGEX MATCHALL "\n" lines "${a}")
  list(LENGTH lines n)
  if(NOT n EQUAL rows)
    message(FATAL_ERROR "${what}: ${n} rows, expected ${rows}:\n${a}")
  endif()
  message(STATUS "${what}: ${n} rows identical")
endfunction()

if(CHECK STREQUAL "ogr2ogr")
  # The user's command from issue 10, which failed on the mixed layer: plain GPX, exit 0.
  execute_process(COMMAND "${TOOL}" -f GPX "${WORK}/plain.gpx" "${OUT}/route.geojson"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR err MATCHES "unknown geometry type")
    message(FATAL_ERROR "ogr2ogr -f GPX route.geojson: exit ${rc}\n${err}")
  endif()
  expect_layer("${WORK}/plain.gpx" routes "Line String" 1)

  # The commands of docs/gis.md: no error, no misconverted field.
  set(open_options -oo DATE_AS_STRING=YES)
  foreach(layer route route_waypoints goto_waypoints)
    set(src "${OUT}/${layer}.geojson")
    run(ignored "${TOOL}" -f GPX -dsco GPX_USE_EXTENSIONS=YES ${open_options} "${WORK}/${layer}.gpx" "${src}")
    run(ignored "${TOOL}" -f "ESRI Shapefile" ${open_options} "${WORK}/${layer}.shp" "${src}")
    run(ignored "${TOOL}" -f KML ${open_options} "${WORK}/${layer}.kml" "${src}")
  endforeach()
  expect_layer("${WORK}/route.gpx" routes "Line String" 1)
  expect_layer("${WORK}/route.gpx" route_points Point ${route_points})
  expect_layer("${WORK}/route_waypoints.gpx" waypoints Point ${route_points})
  expect_layer("${WORK}/goto_waypoints.gpx" waypoints Point ${goto_points})
  expect_layer("${WORK}/route.shp" route "Line String" 1)
  expect_layer("${WORK}/route_waypoints.shp" route_waypoints Point ${route_points})
  expect_layer("${WORK}/goto_waypoints.shp" goto_waypoints Point ${goto_points})
  expect_layer("${WORK}/route.kml" route "(Line String|Unknown \\(any\\))" 1)
  expect_layer("${WORK}/route_waypoints.kml" route_waypoints "(Point|Unknown \\(any\\))" ${route_points})
  expect_layer("${WORK}/goto_waypoints.kml" goto_waypoints "(Point|Unknown \\(any\\))" ${goto_points})
  # The Shapefile keeps every property name and the full UTC times.
  run(dbf "${OGRINFO}" -ro -al "${WORK}/goto_waypoints.shp")
  foreach(field index name role goto_wpt route_idx t_min_utc t_max_utc slocum_lon slocum_lat)
    if(NOT dbf MATCHES "\n  ${field} \\([A-Za-z]+\\) = ")
      message(FATAL_ERROR "goto_waypoints.shp: no field ${field}:\n${dbf}")
    endif()
  endforeach()
  if(NOT dbf MATCHES "t_max_utc \\(String\\) = 20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]T[0-9][0-9]:[0-9][0-9]:[0-9][0-9]Z")
    message(FATAL_ERROR "goto_waypoints.shp: t_max_utc is not an ISO 8601 UTC time:\n${dbf}")
  endif()
  # Coordinates, names and times survive GeoJSON -> Shapefile exactly.
  csv_rows(a "${OUT}/goto_waypoints.geojson" goto_waypoints "name,t_max_utc" ${open_options})
  csv_rows(b "${WORK}/goto_waypoints.shp" goto_waypoints "name,t_max_utc")
  expect_same("goto waypoints, GeoJSON and Shapefile" "${a}" "${b}" ${goto_points})

elseif(CHECK STREQUAL "gdal_read")
  # Meander's own GPX and KML, read by GDAL: counts, and every coordinate and time equal to the
  # GeoJSON's (the same 7-decimal values, parsed and printed by the same code).
  expect_layer("${OUT}/route.gpx" routes "Line String" 1)
  expect_layer("${OUT}/route.gpx" route_points Point ${route_points})
  expect_layer("${OUT}/route.gpx" waypoints Point ${goto_points})
  expect_layer("${OUT}/route.kml" "goto waypoints" "(Point|Unknown \\(any\\))" ${goto_points})
  run(kml_info "${OGRINFO}" -ro -al -so "${OUT}/route.kml")
  string(REGEX MATCHALL "Layer name: " layers "${kml_info}")
  list(LENGTH layers n)
  if(NOT n EQUAL 2)
    message(FATAL_ERROR "route.kml: ${n} layers, expected the route and the goto folder:\n${kml_info}")
  endif()
  csv_rows(a "${OUT}/route_waypoints.geojson" route_waypoints "name,t_max_utc")
  csv_rows(b "${OUT}/route.gpx" route_points "name,time")
  expect_same("route waypoints, GeoJSON and GPX (time = t_max)" "${a}" "${b}" ${route_points})
  csv_rows(a "${OUT}/goto_waypoints.geojson" goto_waypoints "name,t_max_utc")
  csv_rows(b "${OUT}/route.gpx" waypoints "name,time")
  expect_same("goto waypoints, GeoJSON and GPX" "${a}" "${b}" ${goto_points})
  csv_rows(a "${OUT}/goto_waypoints.geojson" goto_waypoints "name")
  csv_rows(b "${OUT}/route.kml" "goto waypoints" "Name")
  expect_same("goto waypoints, GeoJSON and KML" "${a}" "${b}" ${goto_points})

elseif(CHECK STREQUAL "gpsbabel")
  # gpsbabel reads route.gpx: as many route points and waypoints, and the same coordinates
  # (it prints 9 decimals; trailing zeros dropped they equal the 7-decimal GeoJSON's).
  run(text "${TOOL}" -i gpx -f "${OUT}/route.gpx" -o gpx -F -)
  foreach(kind rtept wpt)
    string(REGEX MATCHALL "<${kind} lat=\"[-0-9.]+\" lon=\"[-0-9.]+\"" points "${text}")
    set(coords_${kind} "")
    foreach(p IN LISTS points)
      string(REGEX MATCH "lat=\"([-0-9.]+)\" lon=\"([-0-9.]+)\"" ignored "${p}")
      set(pair "")
      foreach(v "${CMAKE_MATCH_2}" "${CMAKE_MATCH_1}")
        string(REGEX REPLACE "(\\.[0-9]*[1-9])0+$" "\\1" v "${v}")
        string(REGEX REPLACE "\\.0*$" "" v "${v}")
        list(APPEND pair "${v}")
      endforeach()
      list(JOIN pair "," pair)
      string(APPEND coords_${kind} "${pair}\n")
    endforeach()
    list(LENGTH points n_${kind})
  endforeach()
  if(NOT n_rtept EQUAL route_points OR NOT n_wpt EQUAL goto_points)
    message(FATAL_ERROR "gpsbabel read ${n_rtept} route points and ${n_wpt} waypoints, expected ${route_points} and ${goto_points}")
  endif()
  message(STATUS "gpsbabel: ${n_rtept} route points, ${n_wpt} waypoints")
  foreach(layer route_waypoints goto_waypoints)
    # The coordinates as the file writes them (string(JSON) would reprint them to 17 digits).
    set(expected "")
    file(READ "${OUT}/${layer}.geojson" geojson)
    set(number "[-0-9.eE+]+")
    string(REGEX MATCHALL "\"coordinates\": \\[[ \n]*${number},[ \n]*${number}[ \n]*\\]" points "${geojson}")
    foreach(p IN LISTS points)
      string(REGEX MATCH "\\[[ \n]*(${number}),[ \n]*(${number})" ignored "${p}")
      string(APPEND expected "${CMAKE_MATCH_1},${CMAKE_MATCH_2}\n")
    endforeach()
    if(layer STREQUAL "route_waypoints")
      expect_same("route points, gpsbabel and ${layer}.geojson" "${coords_rtept}" "${expected}" ${route_points})
    else()
      expect_same("waypoints, gpsbabel and ${layer}.geojson" "${coords_wpt}" "${expected}" ${goto_points})
    endif()
  endforeach()

elseif(CHECK STREQUAL "xmllint")
  foreach(f route.gpx route.kml)
    run(ignored "${TOOL}" --noout "${OUT}/${f}")
    message(STATUS "${f}: well-formed XML")
  endforeach()

else()
  message(FATAL_ERROR "gis_round_trip.cmake: unknown CHECK '${CHECK}'")
endif()
