#!/usr/bin/python3
"""Benchmark files and comparators for scripts/bench_forecast_read.sh (issue 11).

  bench_forecast_read.py write DIR         writes the benchmark files into DIR (netCDF4-python,
                                           an independent writer; the big one is ~1.2 GB)
  bench_forecast_read.py write-copernicus DIR
                                           writes only cop_good.nc and cop_bad.nc (for
                                           scripts/bench_plan_chunking.sh)
  bench_forecast_read.py read TOOL FILE [LON_MIN LON_MAX LAT_MIN LAT_MAX [DEPTH_MAX [T0 T1]]]
                                           reads and unpacks u and v over the same subset the
                                           Meander reader keeps (the box plus one point each
                                           side, the levels down to DEPTH_MAX plus one), with
                                           TOOL = netcdf4 (netCDF4-python, auto mask and scale)
                                           or xarray (open_dataset + isel + load), and prints
                                           the seconds, points and valid points.

Files:
  cop_good.nc  Copernicus layout (uo, vo float, _FillValue 1e20, zlib 1), 4.5 x 6 degrees at
               1/12 degree (55 x 73), 12 depths, 480 hourly times, chunks (1, 12, 55, 73)
  cop_bad.nc   the same values chunked 240 times deep: (240, 12, 28, 37)
  hycom_big.nc HYCOM layout (water_u, water_v short, scale_factor 0.001, fill -30000),
               netCDF 64-bit offset, 400 x 400 points, 40 depths, 48 times (bench forecast's)
"""
import sys
import time

import numpy as np


def _copernicus(path, chunks, lon, lat, depth, hours, land):
    import netCDF4
    with netCDF4.Dataset(path, "w", format="NETCDF4") as ds:
        ds.createDimension("time", None)
        ds.createDimension("depth", len(depth))
        ds.createDimension("latitude", len(lat))
        ds.createDimension("longitude", len(lon))
        for name, values, units in (("time", hours, "hours since 1950-01-01"),
                                    ("depth", depth, "m"),
                                    ("latitude", lat, "degrees_north"),
                                    ("longitude", lon, "degrees_east")):
            v = ds.createVariable(name, "f8", (name,))
            v.units = units
            v[:] = values
        ds["depth"].positive = "down"
        ds.bulletin_date = "2024-06-01 00:00:00"
        vars_ = []
        for name, std in (("uo", "eastward_sea_water_velocity"),
                          ("vo", "northward_sea_water_velocity")):
            v = ds.createVariable(name, "f4", ("time", "depth", "latitude", "longitude"),
                                  zlib=True, complevel=1, shuffle=True, chunksizes=chunks,
                                  fill_value=np.float32(1e20))
            v.units = "m s-1"
            v.standard_name = std
            vars_.append(v)
        # Whole variables at once: slice-by-slice writes into 240-deep chunks would recompress
        # each chunk per slice, the writer's side of issue 11.
        x = np.radians(lon)[None, None, :]
        y = np.radians(lat)[None, :, None]
        shape = (len(hours), len(depth), len(lat), len(lon))
        all_u = np.empty(shape, np.float32)
        all_v = np.empty(shape, np.float32)
        for t in range(len(hours)):
            phase = 2 * np.pi * t / 12.42
            e = np.exp(-np.asarray(depth) / 300.0)[:, None, None]
            all_u[t] = e * (0.4 * np.sin(40 * x + 30 * y + 0.1 * t) + 0.1 * np.cos(phase))
            all_v[t] = e * (0.3 * np.cos(35 * x - 25 * y) + 0.1 * np.sin(phase))
        all_u[:, :, land] = 1e20
        all_v[:, :, land] = 1e20
        vars_[0][:] = all_u
        vars_[1][:] = all_v


def _hycom(path, nlon=400, nlat=400, ndepth=40, ntime=48):
    import netCDF4
    lon = 285.0 + 0.04 * np.arange(nlon)
    lat = 36.0 + 0.04 * np.arange(nlat)
    depth = np.array([2.0 * z if z < 10 else 20.0 + 10.0 * (z - 10) for z in range(ndepth)])
    hours = (1717200000.0 - 946684800.0) / 3600.0 + np.arange(ntime)
    with netCDF4.Dataset(path, "w", format="NETCDF3_64BIT_OFFSET") as ds:
        ds.createDimension("time", None)
        ds.createDimension("depth", ndepth)
        ds.createDimension("lat", nlat)
        ds.createDimension("lon", nlon)
        for name, values, units in (("time", hours, "hours since 2000-01-01 00:00:00"),
                                    ("depth", depth, "m"), ("lat", lat, "degrees_north"),
                                    ("lon", lon, "degrees_east")):
            v = ds.createVariable(name, "f8", (name,))
            v.units = units
            v[:] = values
        vs = []
        for name in ("water_u", "water_v"):
            v = ds.createVariable(name, "i2", ("time", "depth", "lat", "lon"),
                                  fill_value=np.int16(-30000))
            v.set_auto_maskandscale(False)
            v.scale_factor = np.float32(0.001)
            v.add_offset = np.float32(0.0)
            v.missing_value = np.int16(-30000)
            v.units = "m/s"
            vs.append(v)
        x = lon[None, :]
        y = lat[:, None]
        land = (x + 0.5 * y) < 285.0 + 0.5 * 36.0 + 0.3
        for t in range(ntime):
            ts = 1717200000.0 + 3600.0 * t
            for c, v in enumerate(vs):
                block = np.empty((ndepth, nlat, nlon), np.int16)
                for k, d in enumerate(depth):
                    e = np.exp(-d / 200.0)
                    if c == 0:
                        f = 0.3 * e * np.sin(0.7 * x + 1e-5 * ts) * np.cos(0.9 * y)
                    else:
                        f = 0.2 * e * np.cos(0.5 * x) * np.sin(1.1 * y - 2e-5 * ts)
                    p = np.round(f / 0.001)
                    p[land] = -30000
                    block[k] = p.astype(np.int16)
                v[t] = block


def write(directory, big=True):
    lon = -72.0 + np.arange(73) / 12.0
    lat = 37.5 + np.arange(55) / 12.0
    depth = np.array([0.494, 1.54, 2.65, 3.82, 5.08, 6.44, 7.93, 9.57, 11.4, 13.5, 15.8, 18.5])
    hours = 650760.0 + np.arange(480)  # 2024-03-29T00Z, hourly
    land = (lon[None, :] + 0.8 * (lat[:, None] - 37.5)) < -69.5  # crosses the box
    _copernicus(f"{directory}/cop_good.nc", (1, 12, 55, 73), lon, lat, depth, hours, land)
    _copernicus(f"{directory}/cop_bad.nc", (240, 12, 28, 37), lon, lat, depth, hours, land)
    if big:
        _hycom(f"{directory}/hycom_big.nc")


def _names(variables):
    for u, v in (("uo", "vo"), ("water_u", "water_v")):
        if u in variables:
            return u, v
    raise SystemExit("no velocity variables")


def _select(coord, lo, hi):
    """Meander's rule: the points inside [lo, hi] plus one on each side."""
    inside = np.nonzero((coord >= lo) & (coord <= hi))[0]
    return max(int(inside[0]) - 1, 0), min(int(inside[-1]) + 2, len(coord))


def read(tool, path, args):
    t0 = time.perf_counter()
    if tool == "xarray":
        import xarray as xr
        ds = xr.open_dataset(path, decode_times=False)
        variables = ds.variables
    else:
        import netCDF4
        ds = netCDF4.Dataset(path)
        variables = ds.variables
    u, v = _names(variables)
    dims = ds[u].dims if tool == "xarray" else ds[u].dimensions
    lon = np.asarray(variables[dims[3]][:])
    lat = np.asarray(variables[dims[2]][:])
    depth = np.asarray(variables[dims[1]][:])
    sl = {dims[0]: slice(None), dims[1]: slice(None), dims[2]: slice(None), dims[3]: slice(None)}
    if len(args) >= 4:
        a = [float(x) for x in args]
        sl[dims[3]] = slice(*_select(lon, a[0], a[1]))
        sl[dims[2]] = slice(*_select(lat, a[2], a[3]))
    if len(args) >= 5:
        last = int(np.nonzero(depth <= float(args[4]))[0][-1])
        sl[dims[1]] = slice(0, min(last + 2, len(depth)))
    out = []
    for name in (u, v):
        if tool == "xarray":
            out.append(ds[name].isel(sl).values)
        else:
            out.append(np.ma.filled(ds[name][tuple(sl[d] for d in dims)].astype(np.float32),
                                    np.nan))
    seconds = time.perf_counter() - t0
    valid = int(np.count_nonzero(~np.isnan(out[0]) & ~np.isnan(out[1])))
    print(f"seconds {seconds:.3f} points {out[0].size} valid {valid} dtype {out[0].dtype}")


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "write":
        write(sys.argv[2])
    elif len(sys.argv) >= 3 and sys.argv[1] == "write-copernicus":
        write(sys.argv[2], big=False)
    elif len(sys.argv) >= 4 and sys.argv[1] == "read":
        read(sys.argv[2], sys.argv[3], sys.argv[4:])
    else:
        raise SystemExit(__doc__)
