#!/usr/bin/env python3
"""Writes a regional forecast whose longitude axis crosses the seam of its own convention, and
the same data without the seam, with python3-netcdf4 and numpy (independently of Meander's
reader, config/netcdf_forecast.cpp).

usage: write_seam_forecast.py KIND SEAM.nc PLAIN.nc

KIND greenwich:    SEAM.nc is a 0..360 file covering 350..10 E, written 350, 350.25, ..., 359.75,
                   0, 0.25, ..., 10 (the raw values fall at Greenwich); PLAIN.nc the same data
                   in -180..180, -10 .. 10, ascending.
KIND antimeridian: SEAM.nc is a -180..180 file covering 170 E .. 170 W, written 170, ..., 180,
                   -179.75, ..., -170; PLAIN.nc the same data in 0..360, 170 .. 190.
KIND greenwich-descending: as greenwich, but SEAM.nc's axis runs east to west (10, ..., 0,
                   359.75, ..., 350) and its data with it.

Grid: 81 longitudes 0.25 degrees apart, latitudes 49 .. 52 (13), depths 0, 10, 50 m, 72 hourly
times from 2024-06-01T00:00Z ("hours since 2024-06-01 00:00:00"); uo/vo float, m s-1,
_FillValue 1e20, a small island of fill values at 51.25 .. 51.75 N, 2 .. 3 degrees east of the
seam. The current, a function of the continuous longitude x (degrees from the seam) and time:
    u = 0.15 + 0.1 sin(2 pi x / 5) cos(2 pi t / 12.42 h) - 0.002 depth_m / 10
    v = 0.05 cos(2 pi (lat - 49) / 3) + 0.03 sin(2 pi t / 12.42 h)
"""
import math
import sys

import numpy as np

NX, DLON = 81, 0.25
LATS = np.arange(13) * 0.25 + 49.0
DEPTHS = np.array([0.0, 10.0, 50.0])
NT = 72


def write(path, lon_raw, x, order):
    import netCDF4

    lon_raw = np.asarray(lon_raw)[order]
    x = np.asarray(x)[order]
    with netCDF4.Dataset(path, "w", format="NETCDF4") as ds:
        ds.Conventions = "CF-1.8"
        ds.title = "Meander seam test (synthetic)"
        ds.createDimension("time", None)
        ds.createDimension("depth", len(DEPTHS))
        ds.createDimension("latitude", len(LATS))
        ds.createDimension("longitude", len(lon_raw))
        t = ds.createVariable("time", "f8", ("time",))
        t.units, t.standard_name, t.calendar, t.axis = ("hours since 2024-06-01 00:00:00", "time",
                                                         "standard", "T")
        t[:] = np.arange(NT, dtype=float)
        d = ds.createVariable("depth", "f4", ("depth",))
        d.units, d.positive, d.standard_name = "m", "down", "depth"
        d[:] = DEPTHS
        la = ds.createVariable("latitude", "f4", ("latitude",))
        la.units, la.standard_name = "degrees_north", "latitude"
        la[:] = LATS
        lo = ds.createVariable("longitude", "f4", ("longitude",))
        lo.units, lo.standard_name = "degrees_east", "longitude"
        lo[:] = lon_raw
        dims = ("time", "depth", "latitude", "longitude")
        uo = ds.createVariable("uo", "f4", dims, fill_value=np.float32(1e20), zlib=True, complevel=1)
        vo = ds.createVariable("vo", "f4", dims, fill_value=np.float32(1e20), zlib=True, complevel=1)
        uo.units = vo.units = "m s-1"
        uo.standard_name = "eastward_sea_water_velocity"
        vo.standard_name = "northward_sea_water_velocity"
        hours = np.arange(NT, dtype=float)[:, None, None, None]
        xx = x[None, None, None, :]
        lat = LATS[None, None, :, None]
        dep = DEPTHS[None, :, None, None]
        tide = 2 * math.pi * hours / 12.42
        u = 0.15 + 0.1 * np.sin(2 * math.pi * xx / 5.0) * np.cos(tide) - 0.002 * dep / 10.0
        v = 0.05 * np.cos(2 * math.pi * (lat - 49.0) / 3.0) + 0.03 * np.sin(tide)
        shape = (NT, len(DEPTHS), len(LATS), len(x))
        u, v = np.broadcast_to(u, shape), np.broadcast_to(v, shape)
        island = np.broadcast_to((lat >= 51.25) & (lat <= 51.75) & (xx >= 2.0) & (xx <= 3.0), shape)
        uo[:] = np.ma.masked_where(island, u.astype(np.float32))
        vo[:] = np.ma.masked_where(island, v.astype(np.float32))
    return "%s (longitudes %g .. %g as written)" % (path, lon_raw[0], lon_raw[-1])


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("greenwich", "antimeridian", "greenwich-descending"):
        sys.exit(__doc__)
    kind, seam, plain = sys.argv[1:]
    x = np.arange(NX) * DLON - 10.0  # degrees from the seam, west to east
    ascending = np.arange(NX)
    if kind.startswith("greenwich"):
        lon_true = x                              # -10 .. 10
        seam_raw = np.mod(lon_true, 360.0)        # 350 .. 359.75, 0 .. 10
        plain_raw = lon_true
    else:
        lon_true = x + 180.0                      # 170 .. 190
        seam_raw = np.where(lon_true > 180.0, lon_true - 360.0, lon_true)  # 170 .. 180, -179.75 ..
        plain_raw = lon_true
    a = write(seam, seam_raw, x, ascending[::-1] if kind.endswith("descending") else ascending)
    b = write(plain, plain_raw, x, ascending)
    print("wrote %s and %s" % (a, b))


if __name__ == "__main__":
    main()
