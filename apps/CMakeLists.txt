# Output writers (route.json, route.csv, plot.svg, operator files) behind one interface and one
# list (output_writer.hpp): a library so tests can check them without files.
add_library(meander_report STATIC
  report.cpp
  svg_canvas.cpp
  plot_layers.cpp
  operator_outputs.cpp
  gis_outputs.cpp
  output_writer.cpp
  report_writers.cpp
  operator_writers.cpp
)
target_include_directories(meander_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_report PUBLIC meander_domain PRIVATE meander_geodesy nlohmann_json::nlohmann_json meander_options)

# The daemon's pieces that tests check without the actor runtime (telemetry, status.json,
# inputs), and the operator files shared by `plan` and `daemon`.
add_library(meander_daemon STATIC
  daemon_io.cpp
  daemon_inputs.cpp
  plan_outputs.cpp
)
target_include_directories(meander_daemon PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_daemon PUBLIC meander_config meander_report meander_domain
                      PRIVATE nlohmann_json::nlohmann_json meander_options)

# One mission under way (PlannerRuntime and what follows from its events), shared by
# `meander daemon` and `meander scenario`; tests/session_tests.cpp checks it without processes.
add_library(meander_session STATIC
  plan_session.cpp
)
target_include_directories(meander_session PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_session PUBLIC meander_actors meander_config meander_daemon meander_report
                      PRIVATE nlohmann_json::nlohmann_json meander_options)

add_executable(meander
  main.cpp
  plan_command.cpp
  bench_command.cpp
  forecast_command.cpp
  bench_actors.cpp
  scenario_command.cpp
  daemon_command.cpp
)
target_link_libraries(meander PRIVATE meander_session meander_daemon meander_actors meander_config meander_netcdf meander_geodesy meander_report
                      meander_domain CLI11::CLI11
                      nlohmann_json::nlohmann_json meander_options)

# The example missions' forecast files: synthetic, deterministic, written by the build (they are
# not committed; config/examples/forecasts/ is ignored by git).
set(MEANDER_EXAMPLE_FORECASTS ${PROJECT_SOURCE_DIR}/config/examples/forecasts)
foreach(layout hycom copernicus)
  set(file ${MEANDER_EXAMPLE_FORECASTS}/nj_shelf_${layout}.nc)
  add_custom_command(OUTPUT ${file}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MEANDER_EXAMPLE_FORECASTS}
    COMMAND $<TARGET_FILE:meander> forecast synth --kind nj-shelf --layout ${layout} --out ${file}
    DEPENDS meander ${CMAKE_CURRENT_SOURCE_DIR}/forecast_command.cpp
    COMMENT "Writing the example forecast nj_shelf_${layout}.nc"
    VERBATIM)
  list(APPEND meander_example_files ${file})
endforeach()
add_custom_target(example_forecasts ALL DEPENDS ${meander_example_files})
