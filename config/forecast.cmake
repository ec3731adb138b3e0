# The forecast module (meander_forecast): netCDF forecast files -> ForecastGrid
# (netcdf_forecast.cpp), and a forecast mission's snapshots, fields per dive profile and
# land-masked grid (forecast_snapshot.cpp). No YAML. meander_netcdf is its old name, kept as an
# alias. Included from config/CMakeLists.txt.
#
# netCDF-C is found through its CMake package when that package is usable, else pkg-config, else
# a plain find_library/find_path. Debian's netCDFTargets.cmake hard-codes absolute paths of
# netCDF's own dependencies (HDF5, curl, libsz, ...); when one of them is missing the package
# would only fail at link time, so it is checked here and skipped. libnetcdf.so carries its own
# dependencies, so -lnetcdf alone links.
#
# meander_netcdf_c is a plain INTERFACE target (visible from every directory, unlike imported
# targets) so tests that write netCDF fixtures can use the same library.

if(NOT TARGET meander_netcdf_c)
  add_library(meander_netcdf_c INTERFACE)
  set(_meander_netcdf_how "")

  find_package(netCDF CONFIG QUIET)
  if(netCDF_FOUND AND TARGET netCDF::netcdf)
    get_target_property(_meander_nc_deps netCDF::netcdf INTERFACE_LINK_LIBRARIES)
    set(_meander_nc_usable TRUE)
    if(_meander_nc_deps)
      foreach(_dep IN LISTS _meander_nc_deps)
        if(IS_ABSOLUTE "${_dep}" AND NOT EXISTS "${_dep}")
          message(STATUS "netCDF CMake package lists missing ${_dep}; not using it")
          set(_meander_nc_usable FALSE)
        endif()
      endforeach()
    endif()
    if(_meander_nc_usable)
      target_link_libraries(meander_netcdf_c INTERFACE netCDF::netcdf)
      set(_meander_netcdf_how "CMake package netCDF ${netCDF_VERSION}")
    endif()
  endif()

  if(NOT _meander_netcdf_how)
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(MEANDER_NETCDF QUIET IMPORTED_TARGET netcdf)
      if(MEANDER_NETCDF_FOUND)
        target_link_libraries(meander_netcdf_c INTERFACE PkgConfig::MEANDER_NETCDF)
        set(_meander_netcdf_how "pkg-config netcdf ${MEANDER_NETCDF_VERSION}")
      endif()
    endif()
  endif()

  if(NOT _meander_netcdf_how)
    find_path(MEANDER_NETCDF_INCLUDE_DIR netcdf.h)
    find_library(MEANDER_NETCDF_LIBRARY netcdf)
    if(NOT MEANDER_NETCDF_INCLUDE_DIR OR NOT MEANDER_NETCDF_LIBRARY)
      message(FATAL_ERROR "netCDF-C not found (Debian: apt-get install libnetcdf-dev)")
    endif()
    target_include_directories(meander_netcdf_c INTERFACE ${MEANDER_NETCDF_INCLUDE_DIR})
    target_link_libraries(meander_netcdf_c INTERFACE ${MEANDER_NETCDF_LIBRARY})
    set(_meander_netcdf_how "${MEANDER_NETCDF_LIBRARY}")
  endif()
  message(STATUS "netCDF-C: ${_meander_netcdf_how}")
endif()

add_library(meander_forecast STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/netcdf_forecast.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/roms_forecast.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/forecast_snapshot.cpp)
target_include_directories(meander_forecast PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(meander_forecast PUBLIC meander_domain PRIVATE meander_netcdf_c meander_options ${CMAKE_DL_LIBS})
add_library(meander_netcdf ALIAS meander_forecast)

# The reader's unpacking must round exactly as `p * scale + offset`, then `* unit`, in double
# (bit-identical results on every target): no fused multiply-adds, whatever -march says.
# -fno-trapping-math lets GCC if-convert, and so vectorise, its branch-free unpacking loops;
# it changes no value (the reader never looks at floating-point exception flags).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/netcdf_forecast.cpp PROPERTIES
    COMPILE_OPTIONS "-ffp-contract=off;-fno-trapping-math")
endif()

# scripts/bench_forecast_read.sh times the reader with this, next to netCDF4-python and xarray.
add_executable(forecast_read_bench ${CMAKE_CURRENT_SOURCE_DIR}/forecast_read_bench.cpp)
target_link_libraries(forecast_read_bench PRIVATE meander_forecast meander_options)
