# The departure-time scanner (actor-runtime issue): fans whole searches over departure times
# across its own search workers. Included OPTIONAL from actors/CMakeLists.txt.
target_sources(meander_actors PRIVATE ${CMAKE_CURRENT_LIST_DIR}/departure_scanner.cpp)
