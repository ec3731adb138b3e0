# The CAF actor runtime (actor-runtime issue). CAF 0.17.6 on Debian bookworm ships neither a
# CMake package nor a pkg-config file: find it by hand behind one imported target.
find_path(MEANDER_CAF_INCLUDE_DIR caf/all.hpp)
find_library(MEANDER_CAF_CORE_LIBRARY caf_core)
if(NOT MEANDER_CAF_INCLUDE_DIR OR NOT MEANDER_CAF_CORE_LIBRARY)
  message(FATAL_ERROR "CAF 0.17 not found (caf/all.hpp, libcaf_core): apt-get install libcaf-dev")
endif()
add_library(meander_caf INTERFACE IMPORTED GLOBAL)
target_include_directories(meander_caf SYSTEM INTERFACE ${MEANDER_CAF_INCLUDE_DIR})
target_link_libraries(meander_caf INTERFACE ${MEANDER_CAF_CORE_LIBRARY} Threads::Threads)
if(MEANDER_UBSAN_IGNORELIST_MD5)
  # UBSan's CAF exclusion changed (top CMakeLists.txt): recompile everything that includes CAF.
  target_compile_definitions(meander_caf INTERFACE MEANDER_UBSAN_IGNORELIST_MD5=${MEANDER_UBSAN_IGNORELIST_MD5})
endif()

# The io middleman (libcaf_io), for `meander evaluate --serve/--nodes` only
# (apps/evaluate_distributed.cpp, the one translation unit that includes caf/io).
find_library(MEANDER_CAF_IO_LIBRARY caf_io)
if(NOT MEANDER_CAF_IO_LIBRARY)
  message(FATAL_ERROR "CAF 0.17 io middleman not found (libcaf_io): apt-get install libcaf-dev")
endif()
add_library(meander_caf_io INTERFACE IMPORTED GLOBAL)
target_link_libraries(meander_caf_io INTERFACE ${MEANDER_CAF_IO_LIBRARY} meander_caf)
# TLS for the middleman (libcaf_openssl): optional. Without it `--tls` says so and exits 2.
find_library(MEANDER_CAF_OPENSSL_LIBRARY caf_openssl)
find_path(MEANDER_CAF_OPENSSL_INCLUDE_DIR caf/openssl/all.hpp)
if(MEANDER_CAF_OPENSSL_LIBRARY AND MEANDER_CAF_OPENSSL_INCLUDE_DIR)
  target_link_libraries(meander_caf_io INTERFACE ${MEANDER_CAF_OPENSSL_LIBRARY})
  set(MEANDER_HAVE_CAF_OPENSSL ON CACHE INTERNAL "libcaf_openssl found")
else()
  set(MEANDER_HAVE_CAF_OPENSSL OFF CACHE INTERNAL "libcaf_openssl found")
  message(STATUS "libcaf_openssl not found: meander evaluate --tls is disabled")
endif()

# Only these translation units include CAF headers (they compile slowly).
add_library(meander_actors STATIC
  protocol.cpp
  costing.cpp
  search_coordinator.cpp
  departure_scanner.cpp
  battery_monitor.cpp
  forecast_ingest.cpp
  current_interpolation.cpp
  runtime.cpp
)
target_include_directories(meander_actors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_actors PUBLIC meander_domain meander_config meander_caf PRIVATE meander_options)
