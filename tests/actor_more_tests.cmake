# Further actor-runtime test binaries (departure scanner, battery monitor), each defined by its
# own fragment when present.
foreach(fragment actor_scan_tests.cmake battery_tests.cmake)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/${fragment})
    include(${CMAKE_CURRENT_LIST_DIR}/${fragment})
  endif()
endforeach()
