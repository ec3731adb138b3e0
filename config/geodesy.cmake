# Planning frame <-> WGS84 (LocalCartesianMapping) over GeographicLib; included from
# config/CMakeLists.txt.
#
# Debian's libgeographiclib-dev 2.1.2 ships no CMake config package, only a find module in
# /usr/share/cmake/geographiclib that sets variables. Prefer an upstream config package
# (GeographicLib::GeographicLib) when one is installed, else wrap the library in an imported
# target of the same name.
if(NOT TARGET GeographicLib::GeographicLib)
  find_package(GeographicLib CONFIG QUIET)
  if(TARGET GeographicLib::GeographicLib)
    # Static meander_geodesy carries the link to its consumers in tests/ and apps/, so the
    # imported target must be visible there (an ALIAS already resolves globally).
    get_target_property(_meander_geo_alias GeographicLib::GeographicLib ALIASED_TARGET)
    if(NOT _meander_geo_alias)
      set_target_properties(GeographicLib::GeographicLib PROPERTIES IMPORTED_GLOBAL TRUE)
    endif()
    unset(_meander_geo_alias)
  endif()
endif()
if(NOT TARGET GeographicLib::GeographicLib)
  find_path(MEANDER_GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
  find_library(MEANDER_GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED GLOBAL)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION "${MEANDER_GEOGRAPHICLIB_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${MEANDER_GEOGRAPHICLIB_INCLUDE_DIR}")
endif()

add_library(meander_geodesy STATIC ${CMAKE_CURRENT_LIST_DIR}/geodesy.cpp)
target_include_directories(meander_geodesy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_geodesy PUBLIC meander_domain
                      PRIVATE GeographicLib::GeographicLib meander_options)
