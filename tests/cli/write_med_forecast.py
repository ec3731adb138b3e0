#!/usr/bin/env python3
"""Writes a small Copernicus-Mediterranean-like forecast with python3-netcdf4, independently of
Meander's own writer: the coverage and first-depth tests of `meander plan`
(tests/cli/sanity_cli_tests.cmake, issue 10).

Grid: longitudes 8.0..9.0, latitudes 43.0..43.8 (Ligurian Sea, all water), 1/20 degree; the
Mediterranean product's 26 shallowest levels, the first at 1.0182 m (not at the surface); 96
hourly times from 2025-03-10T00:00Z to 2025-03-13T23:00Z ("hours since 1900-01-01"). The current
is a uniform eastward 0.1 m/s and northward 0.02 m/s at every level, float with _FillValue 1e20.

usage: write_med_forecast.py OUT.nc
"""
import sys

import netCDF4
import numpy as np

DEPTHS = [1.0182, 3.1657, 5.4649, 7.9203, 10.536, 13.325, 16.298, 19.469, 22.848, 26.449,
          30.284, 34.367, 38.711, 43.328, 48.232, 53.436, 58.952, 64.794, 70.974, 77.505,
          84.399, 91.669, 99.327, 107.38, 115.85, 124.74]
FILL = np.float32(1e20)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    lon = np.linspace(8.0, 9.0, 21)
    lat = np.linspace(43.0, 43.8, 17)
    depth = np.array(DEPTHS, dtype="f4")
    # 2025-03-10T00:00Z in hours since 1900-01-01 (unix 1741564800, 1900 is -2208988800).
    hours = (1741564800.0 + 2208988800.0) / 3600.0 + np.arange(96, dtype="f8")
    with netCDF4.Dataset(sys.argv[1], "w", format="NETCDF4") as nc:
        nc.createDimension("time", None)
        nc.createDimension("depth", len(depth))
        nc.createDimension("latitude", len(lat))
        nc.createDimension("longitude", len(lon))
        t = nc.createVariable("time", "f8", ("time",))
        t.units = "hours since 1900-01-01 00:00:00"
        t.standard_name = "time"
        t.calendar = "gregorian"
        t[:] = hours
        z = nc.createVariable("depth", "f4", ("depth",))
        z.units = "m"
        z.positive = "down"
        z.standard_name = "depth"
        z[:] = depth
        y = nc.createVariable("latitude", "f4", ("latitude",))
        y.units = "degrees_north"
        y.standard_name = "latitude"
        y[:] = lat
        x = nc.createVariable("longitude", "f4", ("longitude",))
        x.units = "degrees_east"
        x.standard_name = "longitude"
        x[:] = lon
        shape = (len(depth), len(lat), len(lon))
        for name, std, value in (("uo", "eastward_sea_water_velocity", 0.1),
                                 ("vo", "northward_sea_water_velocity", 0.02)):
            v = nc.createVariable(name, "f4", ("time", "depth", "latitude", "longitude"),
                                  fill_value=FILL, zlib=True)
            v.standard_name = std
            v.units = "m s-1"
            for k in range(len(hours)):
                v[k] = np.full(shape, value, dtype="f4")
        nc.bulletin_date = "2025-03-10"


if __name__ == "__main__":
    main()
