# The battery monitor (included OPTIONAL from actors/CMakeLists.txt): the glider energy model
# into the pure domain library, the actor into meander_actors.
target_sources(meander_domain PRIVATE ${PROJECT_SOURCE_DIR}/domain/energy_model.cpp)
target_sources(meander_actors PRIVATE ${CMAKE_CURRENT_LIST_DIR}/battery_monitor.cpp)
