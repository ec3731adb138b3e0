#!/usr/bin/python3
"""Writes small forecasts whose global attributes name their provider, with python3-netcdf4
(independent of Meander's writer), for the provider tests of issue 11
(tests/forecast_provider_tests.cpp, tests/cli/provider_cli_tests.cmake).

usage: write_provider_forecasts.py DIR

Every file: 21 x 21 points over 74..73 W, 39..40 N (1/20 degree), depths 0, 10, 20, 50 m,
hourly times, a uniform current of (0.2, 0.05) m/s. The global attributes follow each
provider's conventions (as their servers write them):

  hycom_navo.nc    HYCOM (NAVO GOFS 3.1, netCDF 64-bit offset, 0..360 longitudes, packed
                   shorts): institution, source "HYCOM archive file", title, experiment, the
                   NAVO classification attributes; run 2024-06-01T00Z in tau:time_origin;
                   49 times from the run
  hycom_fnmoc.nc   the same layout from another institution (FNMOC), run 2024-06-01T12Z,
                   times from 12Z: with hycom_navo.nc a series whose files disagree in provider
  copernicus.nc    Copernicus Marine (netCDF-4, chunked, zlib): institution, product_id, title,
                   source, bulletin_date 2024-06-01 00:00:00; 49 times
  hostile.nc       HYCOM layout (netCDF-4, for the NC_STRING) whose attributes are hostile: a 10 kB institution with
                   terminal escapes, newlines, invalid UTF-8, a bidi override and a C1 control;
                   a title of type NC_STRING with escapes; a numeric source; experiment with
                   a newline
"""
import sys

import netCDF4
import numpy as np

FILL = -30000
LON = np.linspace(286.0, 287.0, 21)
LAT = np.linspace(39.0, 40.0, 21)
DEPTH = np.array([0.0, 10.0, 20.0, 50.0])
HOURS_2024_06_01 = (1717200000.0 - 946684800.0) / 3600.0  # hours since 2000-01-01


def hycom(path, run, first_hour, ntimes, globals_, fmt="NETCDF3_64BIT_OFFSET"):
    with netCDF4.Dataset(path, "w", format=fmt) as nc:
        nc.createDimension("time", None)
        nc.createDimension("depth", len(DEPTH))
        nc.createDimension("lat", len(LAT))
        nc.createDimension("lon", len(LON))
        t = nc.createVariable("time", "f8", ("time",))
        t.units = "hours since 2000-01-01 00:00:00"
        t.calendar = "standard"
        t[:] = HOURS_2024_06_01 + first_hour + np.arange(ntimes)
        tau = nc.createVariable("tau", "f8", ("time",))
        tau.units = "hours since analysis"
        tau.time_origin = run
        tau[:] = np.arange(ntimes, dtype="f8")
        for name, values, units in (("depth", DEPTH, "m"), ("lat", LAT, "degrees_north"),
                                    ("lon", LON, "degrees_east")):
            v = nc.createVariable(name, "f8", (name,))
            v.units = units
            v[:] = values
        nc["depth"].positive = "down"
        for name, std, value in (("water_u", "eastward_sea_water_velocity", 0.2),
                                 ("water_v", "northward_sea_water_velocity", 0.05)):
            v = nc.createVariable(name, "i2", ("time", "depth", "lat", "lon"), fill_value=FILL)
            v.set_auto_maskandscale(False)
            v.standard_name = std
            v.units = "m/s"
            v.scale_factor = np.float32(0.001)
            v.add_offset = np.float32(0.0)
            v.missing_value = np.int16(FILL)
            v[:] = np.full((ntimes, len(DEPTH), len(LAT), len(LON)), round(value / 0.001), "i2")
        for name, value in globals_:
            if isinstance(value, tuple) and value[0] == "string":  # an NC_STRING attribute
                nc.setncattr_string(name, value[1])
            else:
                nc.setncattr(name, value)


def copernicus(path):
    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        nc.createDimension("time", None)
        nc.createDimension("depth", len(DEPTH))
        nc.createDimension("latitude", len(LAT))
        nc.createDimension("longitude", len(LON))
        t = nc.createVariable("time", "f8", ("time",))
        t.units = "hours since 1950-01-01"
        t[:] = (1717200000.0 + 631152000.0) / 3600.0 + np.arange(49)
        for name, values, units in (("depth", DEPTH, "m"), ("latitude", LAT, "degrees_north"),
                                    ("longitude", LON - 360.0, "degrees_east")):
            v = nc.createVariable(name, "f8", (name,))
            v.units = units
            v[:] = values
        nc["depth"].positive = "down"
        for name, std, value in (("uo", "eastward_sea_water_velocity", 0.2),
                                 ("vo", "northward_sea_water_velocity", 0.05)):
            v = nc.createVariable(name, "f4", ("time", "depth", "latitude", "longitude"),
                                  zlib=True, complevel=1, shuffle=True, chunksizes=(1, 4, 21, 21),
                                  fill_value=np.float32(1e20))
            v.standard_name = std
            v.units = "m s-1"
            v[:] = np.full((49, len(DEPTH), len(LAT), len(LON)), value, "f4")
        nc.Conventions = "CF-1.6"
        nc.institution = "Mercator Ocean International"
        nc.product_id = "GLOBAL_ANALYSISFORECAST_PHY_001_024"
        nc.title = "Global Ocean Physics Analysis and Forecast"
        nc.source = "MERCATOR GLO12"
        nc.bulletin_date = "2024-06-01 00:00:00"


NAVO = [
    ("classification_level", "UNCLASSIFIED"),
    ("distribution_statement", "Approved for public release. Distribution unlimited."),
    ("institution", "Naval Oceanographic Office"),
    ("source", "HYCOM archive file"),
    ("title", "HYCOM GOFS 3.1"),
    ("experiment", "93.0"),
    ("history", "archv2ncdf3z"),
    ("Conventions", "CF-1.6 NAVO_netcdf_v1.1"),
]
FNMOC = [
    ("institution", "Fleet Numerical Meteorology and Oceanography Center"),
    ("source", "HYCOM archive file"),
    ("Conventions", "CF-1.6 NAVO_netcdf_v1.1"),
]
HOSTILE_INSTITUTION = (b"Evil\x1b[2J\x1b]0;pwned\x07 Institute\r\n\tof\x00 Oceans \xff\xfe\xc0\xaf"
                       + "\u202egnirts desrever\u202c \u0085next".encode("utf-8") + b" A" * 5000)
HOSTILE = [
    ("institution", HOSTILE_INSTITUTION),
    ("title", ("string", "\x1b[31mred\x1b[0m title\nsecond line")),
    ("source", np.int32(42)),
    ("experiment", "93.0\n; rm -rf /"),
]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    hycom(f"{d}/hycom_navo.nc", "2024-06-01 00:00:00", 0, 49, NAVO)
    hycom(f"{d}/hycom_fnmoc.nc", "2024-06-01 12:00:00", 12, 49, FNMOC)
    hycom(f"{d}/hostile.nc", "2024-06-01 00:00:00", 0, 49, HOSTILE, "NETCDF4")  # NC_STRING needs it
    copernicus(f"{d}/copernicus.nc")


if __name__ == "__main__":
    main()
