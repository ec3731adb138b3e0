#!/usr/bin/python3
"""Tricky packed forecast files and what netCDF4-python makes of them, for the bit-identity test
of the forecast reader (tests/forecast_tests.cpp, "[python]"). Independent of Meander: the files
are written by netCDF4-python and the expected grids come from netCDF4-python reading them.

  write_packed_reference.py OUT_DIR      writes OUT_DIR/{classic,unsigned,floats}.nc and, for
                                         each, NAME.expected (layout below)

Files (every axis that Meander sorts is stored in some other order somewhere):
  classic.nc   netCDF 64-bit offset. u: short, scale_factor 0.0005f, add_offset 0.25f,
               _FillValue, two more missing_values, valid_min/valid_max. v: int, cm/s,
               scale_factor 0.001 and add_offset 0.5 (doubles), _FillValue, valid_range.
               Global longitudes 0..355 (a box across 0 is read in two runs), latitudes and
               depths descending.
  unsigned.nc  netCDF-4, zlib, chunks (4, 2, 16, 16). u: short _Unsigned (0..65535),
               _FillValue -1 (65535), valid_max -5536 (60000). v: byte _Unsigned,
               _FillValue -1 (255), valid_range (0, -56) = (0, 200). Longitudes descending,
               depth positive up (negative), times descending.
  floats.nc    netCDF-4, zlib, chunks (5, 3, 7, 9) that do not divide the grid. u: float,
               _FillValue 1e20, NaN values, missing_value -999, valid_min -15 (values below it
               are masked, not implausible). v: double, _FillValue -9999.

Expected values: the mask is netCDF4-python's own (automatic mask and scale: _FillValue,
missing_value, valid_*, _Unsigned); the values are the CF rule on the raw data in double
precision, `(raw * scale_factor + add_offset) * unit`, rounded once to float32 (what Meander
promises; netCDF4-python's own float32 arithmetic rounds each term, so it is only checked to
within float32 rounding of the largest value), NaN where masked or NaN, and where the other component is
NaN. Axes sorted ascending (depth positive down), times ascending.

NAME.expected: little-endian; 4 uint64 (nt, nz, ny, nx), then lon (nx float64, as stored),
lat (ny), depth (nz, metres positive down), time (nt, unix seconds), then u and v
(nt*nz*ny*nx float32 each, C order).
"""
import sys

import netCDF4
import numpy as np

RNG = np.random.default_rng(20261221)


def _axes(ds, nt, depth, lat, lon, depth_positive="down", time_step=3.0):
    ds.createDimension("time", None)
    ds.createDimension("depth", len(depth))
    ds.createDimension("lat", len(lat))
    ds.createDimension("lon", len(lon))
    t = ds.createVariable("time", "f8", ("time",))
    t.units = "hours since 2024-06-01 00:00:00"
    t[:] = time_step * np.arange(nt) if time_step > 0 else -time_step * np.arange(nt)[::-1]
    z = ds.createVariable("depth", "f8", ("depth",))
    z.units = "m"
    z.positive = depth_positive
    z[:] = depth
    y = ds.createVariable("lat", "f8", ("lat",))
    y.units = "degrees_north"
    y[:] = lat
    x = ds.createVariable("lon", "f8", ("lon",))
    x.units = "degrees_east"
    x[:] = lon


def _smooth(shape, amplitude):
    """A smooth field plus noise, in [-amplitude, amplitude]."""
    nt, nz, ny, nx = shape
    t, z, y, x = np.meshgrid(np.arange(nt), np.arange(nz), np.arange(ny), np.arange(nx),
                             indexing="ij")
    f = np.sin(0.3 * x + 0.2 * y + 0.5 * t) * np.cos(0.4 * z + 0.1 * y)
    f = 0.9 * f + 0.1 * RNG.uniform(-1.0, 1.0, shape)
    return amplitude * f


def _sprinkle(a, fraction, values):
    """Sets a random `fraction` of `a` to values drawn from `values`."""
    flat = a.reshape(-1)
    idx = RNG.choice(flat.size, int(fraction * flat.size), replace=False)
    flat[idx] = RNG.choice(np.asarray(values, dtype=a.dtype), idx.size)


def _var(ds, name, dtype, units, atts, raw, **kw):
    atts = dict(atts)
    fill = atts.pop("_FillValue", None)
    v = ds.createVariable(name, dtype, ("time", "depth", "lat", "lon"), fill_value=fill, **kw)
    v.set_auto_maskandscale(False)
    for key, value in atts.items():
        v.setncattr(key, value)
    v.units = units
    v[:] = raw


def write_classic(path):
    nt, depth = 16, np.array([200.0, 100.0, 50.0, 20.0, 5.0, 0.0])
    lat = np.linspace(45.0, 30.0, 40)  # descending
    lon = np.arange(0.0, 360.0, 5.0)   # global, 0..355
    shape = (nt, len(depth), len(lat), len(lon))
    with netCDF4.Dataset(path, "w", format="NETCDF3_64BIT_OFFSET") as ds:
        _axes(ds, nt, depth, lat, lon)
        u = np.round(_smooth(shape, 29000.0)).astype(np.int16)
        _sprinkle(u, 0.05, [-32767])                   # _FillValue
        _sprinkle(u, 0.03, [-32000, -31999])           # missing_value
        _sprinkle(u, 0.03, [-32768, -30001, 30001, 32767])  # outside valid_min/max
        _sprinkle(u, 0.01, [-30000, 30000])            # the range's own ends: kept
        _var(ds, "u", "i2", "m/s",
             {"_FillValue": np.int16(-32767), "missing_value": np.array([-32000, -31999], "i2"),
              "valid_min": np.int16(-30000), "valid_max": np.int16(30000),
              "scale_factor": np.float32(0.0005), "add_offset": np.float32(0.25)}, u)
        v = np.round(_smooth(shape, 1.4e6)).astype(np.int32)
        _sprinkle(v, 0.05, [-999999])
        _sprinkle(v, 0.02, [-1600000, 1600000])         # outside valid_range
        _var(ds, "v", "i4", "cm/s",
             {"_FillValue": np.int32(-999999), "valid_range": np.array([-1500000, 1500000], "i4"),
              "scale_factor": np.float64(0.001), "add_offset": np.float64(0.5)}, v)


def write_unsigned(path):
    nt, depth = 16, np.array([0.0, -10.0, -30.0, -60.0])  # positive up
    lat = np.linspace(40.0, 42.5, 64)
    lon = np.linspace(-60.0, -64.0, 80)                    # descending
    shape = (nt, len(depth), len(lat), len(lon))
    with netCDF4.Dataset(path, "w", format="NETCDF4") as ds:
        _axes(ds, nt, depth, lat, lon, depth_positive="up", time_step=-1.0)
        kw = dict(zlib=True, complevel=1, chunksizes=(4, 2, 16, 16))
        u = np.round(30000.0 + _smooth(shape, 30000.0)).astype(np.uint16)  # 0..60000
        _sprinkle(u, 0.05, [65535])                        # _FillValue -1
        _sprinkle(u, 0.03, [60001, 65534])                 # above valid_max
        _sprinkle(u, 0.01, [60000, 0, 32767, 32768])       # kept
        _var(ds, "u", "i2", "m/s",
             {"_FillValue": np.int16(-1), "valid_max": np.int16(-5536), "_Unsigned": "true",
              "scale_factor": np.float32(1e-4), "add_offset": np.float32(-3.0)},
             u.view(np.int16), **kw)
        v = np.round(100.0 + _smooth(shape, 100.0)).astype(np.uint8)       # 0..200
        _sprinkle(v, 0.05, [255])
        _sprinkle(v, 0.03, [201, 254])
        _sprinkle(v, 0.01, [127, 128, 200, 0])
        _var(ds, "v", "i1", "m/s",
             {"_FillValue": np.int8(-1), "valid_range": np.array([0, -56], "i1"),
              "_Unsigned": "true", "scale_factor": np.float32(0.02),
              "add_offset": np.float32(-2.5)},
             v.view(np.int8), **kw)


def write_floats(path):
    nt, depth = 12, np.array([0.5, 3.0, 8.0, 15.0, 30.0])
    lat = np.linspace(38.0, 39.5, 31)
    lon = np.linspace(-70.0, -68.0, 41)
    shape = (nt, len(depth), len(lat), len(lon))
    with netCDF4.Dataset(path, "w", format="NETCDF4") as ds:
        _axes(ds, nt, depth, lat, lon)
        kw = dict(zlib=True, complevel=1, shuffle=True, chunksizes=(5, 3, 7, 9))
        u = _smooth(shape, 2.0).astype(np.float32)
        _sprinkle(u, 0.05, [1e20])
        _sprinkle(u, 0.03, [np.nan])
        _sprinkle(u, 0.02, [-999.0])
        _sprinkle(u, 0.02, [-17.0, -15.5, -15.0, -0.0])   # below valid_min: masked; -15 kept
        _var(ds, "u", "f4", "m s-1", {"_FillValue": np.float32(1e20),
                                       "missing_value": np.float32(-999.0),
                                       "valid_min": np.float32(-15.0)}, u, **kw)
        v = _smooth(shape, 1.0)
        _sprinkle(v, 0.05, [-9999.0])
        _sprinkle(v, 0.01, [np.nan, 1e-30, -0.0])
        _var(ds, "v", "f8", "m s-1", {"_FillValue": np.float64(-9999.0)}, v, **kw)


UNIT = {"m/s": 1.0, "m s-1": 1.0, "cm/s": 0.01}


def expected(path, out):
    with netCDF4.Dataset(path) as ds:
        order = []
        coords = {}
        for name in ("time", "depth", "lat", "lon"):
            c = np.asarray(ds[name][:], dtype="f8")
            if name == "depth" and getattr(ds[name], "positive", "down") == "up":
                c = -c
            coords[name] = c
            order.append(np.argsort(c, kind="stable"))
        grids = []
        for name in ("u", "v"):
            var = ds[name]
            masked = var[:]  # netCDF4-python's automatic mask and scale
            mask = np.ma.getmaskarray(masked)
            var.set_auto_maskandscale(False)
            raw = np.asarray(var[:])
            if getattr(var, "_Unsigned", "false") == "true":
                raw = raw.view(raw.dtype.str.replace("i", "u"))
            scale = float(getattr(var, "scale_factor", 1.0))
            offset = float(getattr(var, "add_offset", 0.0))
            value = ((raw.astype("f8") * scale + offset) * UNIT[var.units]).astype("f4")
            value[mask] = np.nan
            mine = np.ma.filled(masked.astype("f8") * UNIT[var.units], np.nan)
            both = ~np.isnan(mine) & ~np.isnan(value)
            assert np.array_equal(np.isnan(mine), np.isnan(value)), name
            tol = 4e-7 * np.abs(value[both]).max()  # float32 rounding of scale and offset terms
            assert np.allclose(mine[both], value[both], rtol=0.0, atol=tol), name
            for axis, o in enumerate(order):
                value = np.take(value, o, axis=axis)
            grids.append(value)
        land = np.isnan(grids[0]) | np.isnan(grids[1])
        for g in grids:
            g[land] = np.nan
        with open(out, "wb") as f:
            f.write(np.array(grids[0].shape, "<u8").tobytes())
            coords["time"] = 1717200000.0 + 3600.0 * coords["time"]  # unix seconds
            for name, o in (("lon", order[3]), ("lat", order[2]), ("depth", order[1]),
                            ("time", order[0])):
                f.write(coords[name][o].astype("<f8").tobytes())
            for g in grids:
                f.write(g.astype("<f4").tobytes())


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    for name, writer in (("classic", write_classic), ("unsigned", write_unsigned),
                         ("floats", write_floats)):
        path = f"{sys.argv[1]}/{name}.nc"
        writer(path)
        expected(path, f"{sys.argv[1]}/{name}.expected")


if __name__ == "__main__":
    main()
