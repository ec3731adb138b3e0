# The GIS files of a geographic plan (route.geojson, route_waypoints.geojson,
# goto_waypoints.geojson, route.gpx, route.kml) opened by the tools pilots and GIS users have:
# GDAL's ogr2ogr converts the GeoJSON layers to GPX, ESRI Shapefile and KML and ogrinfo counts
# the features; GDAL and gpsbabel read Meander's own GPX and KML back with the same points;
# xmllint finds them well-formed. Included from tests/CMakeLists.txt.
#
# The tools are optional (gdal-bin, gpsbabel, libxml2-utils; docs/gis.md): the tests are always
# registered and a missing tool makes its test print "SKIPPED: ..." and count as skipped.

if(NOT TARGET meander)
  return()
endif()

set(MEANDER_GIS_DIR ${CMAKE_CURRENT_BINARY_DIR}/gis)
set(MEANDER_GIS_OUT ${MEANDER_GIS_DIR}/out_nj_shelf_hycom)
set(MEANDER_GIS_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/gis_round_trip.cmake)
file(MAKE_DIRECTORY ${MEANDER_GIS_DIR})

find_program(MEANDER_OGR2OGR ogr2ogr)
find_program(MEANDER_OGRINFO ogrinfo)
find_program(MEANDER_GPSBABEL gpsbabel)
find_program(MEANDER_XMLLINT xmllint)

# The plan every check reads: the HYCOM-layout New Jersey shelf example, all ten outputs.
set(out ${MEANDER_GIS_OUT})
add_test(NAME gis_plan_nj_shelf_hycom_writes_the_gis_files
         COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:meander>"
                 "-DARGS=plan|--config|${PROJECT_SOURCE_DIR}/config/examples/nj_shelf_hycom.yaml|--out|${out}"
                 -DEXPECT_EXIT=0 "-DCLEAN_DIR=${out}"
                 "-DEXPECT_FILES=${out}/route.json|${out}/route.geojson|${out}/route_waypoints.geojson|${out}/goto_waypoints.geojson|${out}/route.gpx|${out}/route.kml|${out}/goto_l10.ma"
                 -P ${CMAKE_CURRENT_LIST_DIR}/expect_exit.cmake)
set_tests_properties(gis_plan_nj_shelf_hycom_writes_the_gis_files PROPERTIES
                     FIXTURES_SETUP gis_nj_shelf TIMEOUT 120 LABELS "cli;gis")

# gis_check(<test name> <check> <tool>)
function(gis_check name check tool)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DCHECK=${check} -DOUT=${MEANDER_GIS_OUT}
                   -DWORK=${MEANDER_GIS_DIR}/${check} "-DTOOL=${tool}" "-DOGRINFO=${MEANDER_OGRINFO}"
                   -P ${MEANDER_GIS_SCRIPT})
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED gis_nj_shelf TIMEOUT 120
                       LABELS "cli;gis" SKIP_REGULAR_EXPRESSION "SKIPPED: [a-z0-9]+ not found")
endfunction()

gis_check(gis_ogr2ogr_converts_the_geojson_layers_to_gpx_shapefile_and_kml ogr2ogr "${MEANDER_OGR2OGR}")
gis_check(gis_gdal_reads_meanders_gpx_and_kml_with_the_geojson_points gdal_read "${MEANDER_OGR2OGR}")
gis_check(gis_gpsbabel_reads_route_gpx_with_the_geojson_points gpsbabel "${MEANDER_GPSBABEL}")
gis_check(gis_xmllint_finds_route_gpx_and_kml_well_formed xmllint "${MEANDER_XMLLINT}")
