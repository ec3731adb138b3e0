# YAML mission configuration -> typed settings (MissionConfig) -> the planning problem.
# meander_forecast (forecast.cmake): netCDF reading and forecast snapshots, no YAML.
add_library(meander_config STATIC
  mission_config.cpp
  mission_overrides.cpp
  keep_out_config.cpp
  problem_builder.cpp
  field_sources.cpp
  analytic_field_sources.cpp
  forecast_field_source.cpp
  yaml_reader.cpp
  daemon_config.cpp
  scenario_config.cpp
  study_config.cpp
)
target_include_directories(meander_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_config PUBLIC meander_domain meander_geodesy meander_forecast
                      PRIVATE yaml-cpp nlohmann_json::nlohmann_json meander_options)

include(${CMAKE_CURRENT_SOURCE_DIR}/forecast.cmake)
# Uncertainty from data (issue 13): part of the forecast module, whose snapshots call it.
target_sources(meander_forecast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/uncertainty_calibration.cpp)
include(${CMAKE_CURRENT_SOURCE_DIR}/geodesy.cmake)
