# YAML mission configuration -> domain values.
add_library(meander_config STATIC
  mission_config.cpp
  yaml_reader.cpp
  daemon_config.cpp
  scenario_config.cpp
)
target_include_directories(meander_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_config PUBLIC meander_domain meander_geodesy meander_netcdf
                      PRIVATE yaml-cpp meander_options)

include(${CMAKE_CURRENT_SOURCE_DIR}/forecast.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/geodesy.cmake)
