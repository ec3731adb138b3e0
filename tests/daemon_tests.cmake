# `meander daemon`: unit tests of its pieces (no actor runtime) and, when the meander target
# has the daemon command, bash integration tests that drive it as an operator would
# (tests/daemon/*.sh; bash and coreutils only). Included from tests/CMakeLists.txt.
add_executable(daemon_tests ${CMAKE_CURRENT_LIST_DIR}/daemon_tests.cpp)
target_link_libraries(daemon_tests PRIVATE meander_daemon meander_config meander_geodesy
                      Catch2::Catch2WithMain nlohmann_json::nlohmann_json meander_options)
add_test(NAME daemon_tests COMMAND daemon_tests)

if(TARGET meander)
  find_program(MEANDER_BASH bash)
  if(MEANDER_BASH)
    # Each script: <name>.sh <meander binary> <work folder> <source tree>; exit 0 = pass.
    foreach(script planar geographic check_config fatal disk series split)
      add_test(NAME daemon_${script}
               COMMAND ${MEANDER_BASH} ${CMAKE_CURRENT_LIST_DIR}/daemon/${script}.sh
                       $<TARGET_FILE:meander> ${CMAKE_CURRENT_BINARY_DIR}/daemon_${script}
                       ${PROJECT_SOURCE_DIR})
      set_tests_properties(daemon_${script} PROPERTIES TIMEOUT 60 LABELS daemon)
    endforeach()
    # A compressed soak (scripts/soak.sh): 12 mission hours of hourly forecasts, fixes every 5
    # mission-minutes, corrupt files, SIGHUPs and a kill -9 restart, with RSS, descriptors and
    # status.json checked. The week (--hours 168) is run by hand; figures in docs/daemon.md.
    find_program(MEANDER_PYTHON3 python3)
    if(MEANDER_PYTHON3)
      add_test(NAME daemon_soak_short
               COMMAND ${MEANDER_BASH} ${PROJECT_SOURCE_DIR}/scripts/soak.sh --hours 12
                       --bin $<TARGET_FILE:meander> --work ${CMAKE_CURRENT_BINARY_DIR}/daemon_soak_short)
      set_tests_properties(daemon_soak_short PROPERTIES TIMEOUT 300 LABELS "daemon;soak")
    endif()
    # The geographic test plans through the example forecast the build writes.
    set_tests_properties(daemon_geographic daemon_series daemon_split PROPERTIES REQUIRED_FILES
                         ${PROJECT_SOURCE_DIR}/config/examples/forecasts/nj_shelf_hycom.nc)
    # The series and split tests cut the example forecast with python3-netcdf4; without it,
    # skipped.
    set_tests_properties(daemon_series daemon_split PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  endif()
endif()
