# Command-line tests of `meander scenario` (included from tests/scenario_tests.cmake).
if(NOT TARGET meander)
  return()
endif()
