# Output writers (route.json, route.csv, plot.svg): a library so tests can check them.
add_library(meander_report STATIC
  report.cpp
  operator_outputs.cpp
)
target_include_directories(meander_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_report PUBLIC meander_domain PRIVATE nlohmann_json::nlohmann_json meander_options)

add_executable(meander
  main.cpp
  plan_command.cpp
  bench_command.cpp
)
target_link_libraries(meander PRIVATE meander_config meander_report meander_domain CLI11::CLI11
                      nlohmann_json::nlohmann_json meander_options)
