# Pure planning core: C++17 and Eigen only. No CAF, netCDF, YAML, clocks or threads.
add_library(meander_domain STATIC
  fields.cpp
  current_field.cpp
  uncertainty.cpp
  edge_cost.cpp
  keep_out.cpp
  grid_graph.cpp
  search.cpp
  planner.cpp
  route_refine.cpp
  zermelo.cpp
  paper_problem.cpp
  departure_scan.cpp
  gridded_field.cpp
  utc_time.cpp
  message_format.cpp
  energy_model.cpp
  glider_sim.cpp
  error_field.cpp
  evaluation.cpp
)
target_include_directories(meander_domain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_domain PUBLIC Eigen3::Eigen PRIVATE meander_options)
