# Output writers (route.json, route.csv, plot.svg, operator files) behind one interface and one
# list (output_writer.hpp): a library so tests can check them without files.
add_library(meander_report STATIC
  report.cpp
  coverage_note.cpp
  svg_canvas.cpp
  plot_layers.cpp
  scan_plot.cpp
  scenario_plot.cpp
  evaluate_report.cpp
  operator_outputs.cpp
  gis_outputs.cpp
  output_writer.cpp
  report_writers.cpp
  operator_writers.cpp
  progress.cpp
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
  closed_loop.cpp
  evaluate_study.cpp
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
  evaluate_command.cpp
  evaluate_distributed.cpp
  calibrate_command.cpp
  daemon_command.cpp
)
# `bench paper` compares refined routes with the continuous optimum of the source tree's
# reference file (scripts/zermelo_reference.py) when it is there.
set_property(SOURCE bench_command.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             MEANDER_ZERMELO_REFERENCE="${PROJECT_SOURCE_DIR}/tests/data/zermelo_reference.json")
if(MEANDER_HAVE_CAF_OPENSSL)
  # Only this translation unit uses caf/openssl (the definition stays off the others).
  set_source_files_properties(evaluate_distributed.cpp PROPERTIES COMPILE_DEFINITIONS MEANDER_HAVE_CAF_OPENSSL=1)
endif()
target_link_libraries(meander PRIVATE meander_caf_io meander_session meander_daemon meander_actors meander_config meander_netcdf meander_geodesy meander_report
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

# The man page and bash completion, generated from the binary's own help (scripts/manpage.sh,
# scripts/completion.sh) so they cannot drift from it; installed with the binary.
find_program(MEANDER_BASH_FOR_DOCS bash)
if(MEANDER_BASH_FOR_DOCS)
  set(man_page ${CMAKE_BINARY_DIR}/share/man/man1/meander.1)
  set(completion ${CMAKE_BINARY_DIR}/share/bash-completion/completions/meander)
  add_custom_command(OUTPUT ${man_page} ${completion}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/man/man1
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/bash-completion/completions
    COMMAND ${MEANDER_BASH_FOR_DOCS} -c "\"$0\" \"$1\" \"$2\" > \"$3\"" ${MEANDER_BASH_FOR_DOCS} ${PROJECT_SOURCE_DIR}/scripts/manpage.sh $<TARGET_FILE:meander> ${man_page}
    COMMAND ${MEANDER_BASH_FOR_DOCS} -c "\"$0\" \"$1\" \"$2\" > \"$3\"" ${MEANDER_BASH_FOR_DOCS} ${PROJECT_SOURCE_DIR}/scripts/completion.sh $<TARGET_FILE:meander> ${completion}
    DEPENDS meander ${PROJECT_SOURCE_DIR}/scripts/manpage.sh ${PROJECT_SOURCE_DIR}/scripts/completion.sh
    COMMENT "Writing the meander(1) man page and bash completion from the help"
    VERBATIM)
  add_custom_target(manpage ALL DEPENDS ${man_page} ${completion})
  install(FILES ${man_page} DESTINATION share/man/man1)
  install(FILES ${completion} DESTINATION share/bash-completion/completions)
endif()
install(TARGETS meander RUNTIME DESTINATION bin)
