#!/usr/bin/env python3
"""Writes a small HYCOM-like shelf forecast with python3-netcdf4, independently of Meander's own
writer: the to-the-floor dive-profile test of `meander plan` (tests/cli/floor_cli_tests.cmake).

Grid: longitudes 286.0..287.0 (0..360 like HYCOM, -74..-73), latitudes 39.0..40.0, 1/20 degree;
HYCOM's 32 shallowest GOFS 3.1 levels 0..1000 m; 49 hourly times from 2024-06-01T00Z. The sea
floor slopes from 20 m at the west edge to 200 m at the east edge; every level below the floor
is the fill value, as in HYCOM files. The current is eastward u(z) = 0.2 - 0.0005 z m/s and
northward v = 0.05 m/s, packed as shorts with scale_factor 0.001.

usage: write_shelf_forecast.py OUT.nc
"""
import sys

import netCDF4
import numpy as np

DEPTHS = [0, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 45, 50, 60, 70, 80, 90, 100, 125, 150,
          200, 250, 300, 400, 500, 600, 700, 800, 900, 1000]
FILL = -30000


def floor_m(lon):
    """Sea-floor depth (m) at longitude `lon` (degrees east, 0..360)."""
    return 20.0 + 180.0 * (lon - 286.0)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    lon = np.linspace(286.0, 287.0, 21)
    lat = np.linspace(39.0, 40.0, 21)
    depth = np.array(DEPTHS, dtype="f8")
    hours = (1717200000.0 - 946684800.0) / 3600.0 + np.arange(49, dtype="f8")
    with netCDF4.Dataset(sys.argv[1], "w", format="NETCDF3_64BIT_OFFSET") as nc:
        nc.createDimension("time", None)
        nc.createDimension("depth", len(depth))
        nc.createDimension("lat", len(lat))
        nc.createDimension("lon", len(lon))
        t = nc.createVariable("time", "f8", ("time",))
        t.units = "hours since 2000-01-01 00:00:00"
        t.calendar = "standard"
        t[:] = hours
        tau = nc.createVariable("tau", "f8", ("time",))
        tau.units = "hours since analysis"
        tau.time_origin = "2024-06-01 00:00:00"
        tau[:] = np.arange(49, dtype="f8")
        z = nc.createVariable("depth", "f8", ("depth",))
        z.units = "m"
        z.positive = "down"
        z[:] = depth
        y = nc.createVariable("lat", "f8", ("lat",))
        y.units = "degrees_north"
        y[:] = lat
        x = nc.createVariable("lon", "f8", ("lon",))
        x.units = "degrees_east"
        x[:] = lon
        u_z = 0.2 - 0.0005 * depth  # m/s at each level
        below = depth[:, None, None] > floor_m(lon)[None, None, :] + 0.0 * lat[None, :, None]
        for name, std, values in (("water_u", "eastward_sea_water_velocity", u_z),
                                  ("water_v", "northward_sea_water_velocity", 0.05 + 0.0 * depth)):
            v = nc.createVariable(name, "i2", ("time", "depth", "lat", "lon"), fill_value=FILL)
            v.set_auto_maskandscale(False)
            v.standard_name = std
            v.units = "m/s"
            v.scale_factor = np.float32(0.001)
            v.add_offset = np.float32(0.0)
            v.missing_value = np.int16(FILL)
            packed = np.broadcast_to(np.round(values / 0.001)[:, None, None],
                                     (len(depth), len(lat), len(lon))).astype("i2").copy()
            packed[below] = FILL
            for k in range(len(hours)):
                v[k] = packed


if __name__ == "__main__":
    main()
