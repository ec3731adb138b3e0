#!/usr/bin/env python3
"""Writes the test data of the data-derived uncertainty modes (issue 13) with python3-netcdf4 and
numpy, independently of Meander's own writer and reader: a planning forecast, its ensemble
members, a held-out truth, forecast/analysis pairs for calibration and held-out pairs, the files
of the error cases, and what numpy says the derived quantities are.

Layout (Copernicus-like, netCDF-4): dims (time, depth, latitude, longitude); `uo`/`vo` float32,
units "m s-1", _FillValue 1e20; time "hours since 1950-01-01", global `bulletin_date`.
Grid: longitudes -74..-73 and latitudes 39..39.75 every 1/12 degree (13 x 10), the five
shallowest Copernicus global levels (0.49..5.08 m). Land: a 2 x 2 island at the north-west
corner (fill in every file).

Files written to OUT_DIR:
  forecast.nc           the planning forecast: 49 hourly times from 2024-06-01T00Z
  member01..08.nc       forecast + iid N(0, 0.04 m/s) per point, time and component (seed 1000+k);
                        member03 also misses the column (lat index 2, lon index 10)
  truth01.nc            forecast + one more such draw (seed 2001): held-out truth of the ensemble
  expected_ensemble.nc  float64 env_u, env_v (max |member - forecast| over the members) and
                        q90_u, q90_v (numpy's quantile 0.9, method linear, of |member - forecast|);
                        NaN where the forecast or any member is missing
  pairN_forecast.nc     N = 1..3: 25 hourly times from 2024-05-2N T00Z (a phase-shifted field)
  pairN_analysis.nc     the same field + iid N(0, 0.1 m/s) errors (seed 3000+N), times from
                        hour 6 to hour 30: 19 times in common with the forecast
  holdoutN_*.nc         N = 1, 2: the same construction with seeds 4000+N (days 2024-05-2(5+N))
  member_bad_grid.nc    a member whose latitudes are shifted by 1/24 degree
  analysis_no_common.nc pair 1's analysis with every time 40 h or more after the forecast's
  not_a_forecast.nc     a netCDF file with only a temperature variable `thetao`
  expected.json         numpy's figures: error samples, |e| quantiles 0.95 and 0.9 of the pairs
                        (type 7) and the held-out coverage of those bounds

usage: write_uncertainty_data.py OUT_DIR
"""
import json
import os
import sys

import netCDF4
import numpy as np

LON = np.linspace(-74.0, -73.0, 13)
LAT = np.linspace(39.0, 39.75, 10)
DEPTH = np.array([0.494025, 1.541375, 2.645669, 3.819495, 5.078224])
FILL = np.float32(1e20)
EPOCH_1950_H = -20 * 365.25 * 24.0  # 1950-01-01 in hours since 1970 (1950..1970 has 5 leap years)
MEMBERS = 8
SPREAD = 0.04      # ensemble perturbation sigma, m/s
ERROR = 0.1        # analysis error sigma, m/s


def hours_1950(unix_s):
    return unix_s / 3600.0 - EPOCH_1950_H


def unix(day):
    """Seconds since 1970 of 2024-05-<day> 00Z (day may exceed 31: June)."""
    return 1716163200.0 + (day - 20) * 86400.0  # 2024-05-20T00Z


def land_mask():
    land = np.zeros((len(LAT), len(LON)), dtype=bool)
    land[8:10, 0:2] = True
    return land


def field(times_s, phase):
    """Planning-style current (u, v), float64 [time, depth, lat, lon], NaN on land."""
    t = (np.asarray(times_s) - unix(20))[:, None, None, None] / 3600.0  # absolute: pairs agree
    z = DEPTH[None, :, None, None]
    y = LAT[None, None, :, None]
    x = LON[None, None, None, :]
    shape = (len(times_s), len(DEPTH), len(LAT), len(LON))
    u = (0.2 + 0.1 * np.sin(2 * np.pi * (x + 74.0) + phase) * np.cos(np.pi * (y - 39.0)) +
         0.02 * np.sin(2 * np.pi * t / 12.42)) * (1.0 - 0.02 * z)
    v = (0.05 + 0.05 * np.cos(2 * np.pi * (x + 74.0) + phase)) * (1.0 - 0.02 * z) + 0.0 * t
    u = np.broadcast_to(u, shape).copy()
    v = np.broadcast_to(v, shape).copy()
    land = land_mask()[None, None, :, :]
    u[np.broadcast_to(land, shape)] = np.nan
    v[np.broadcast_to(land, shape)] = np.nan
    return u, v


def write(path, times_s, u, v, lat=LAT, run=None):
    """Writes (u, v) as float32; returns what a reader gets back (float32 values as float64,
    NaN for fill)."""
    with netCDF4.Dataset(path, "w", format="NETCDF4") as nc:
        nc.createDimension("time", len(times_s))
        nc.createDimension("depth", len(DEPTH))
        nc.createDimension("latitude", len(lat))
        nc.createDimension("longitude", len(LON))
        t = nc.createVariable("time", "f8", ("time",))
        t.standard_name = "time"
        t.units = "hours since 1950-01-01"
        t.calendar = "standard"
        t.axis = "T"
        t[:] = hours_1950(np.asarray(times_s))
        d = nc.createVariable("depth", "f4", ("depth",))
        d.standard_name = "depth"
        d.units = "m"
        d.positive = "down"
        d[:] = DEPTH
        y = nc.createVariable("latitude", "f4", ("latitude",))
        y.standard_name = "latitude"
        y.units = "degrees_north"
        y[:] = lat
        x = nc.createVariable("longitude", "f4", ("longitude",))
        x.standard_name = "longitude"
        x.units = "degrees_east"
        x[:] = LON
        out = []
        for name, std, values in (("uo", "eastward_sea_water_velocity", u),
                                  ("vo", "northward_sea_water_velocity", v)):
            var = nc.createVariable(name, "f4", ("time", "depth", "latitude", "longitude"),
                                    fill_value=FILL, zlib=True, complevel=1)
            var.standard_name = std
            var.units = "m s-1"
            var.set_auto_maskandscale(False)
            packed = np.where(np.isfinite(values), values, FILL).astype("f4")
            var[:] = packed
            back = packed.astype("f8")
            back[packed == FILL] = np.nan
            out.append(back)
        nc.Conventions = "CF-1.6"
        nc.bulletin_date = run or "2024-06-01 00:00:00"
    return out


def perturbed(u, v, seed, sigma):
    rng = np.random.default_rng(seed)
    return u + rng.normal(0.0, sigma, u.shape), v + rng.normal(0.0, sigma, v.shape)


def pair(out_dir, stem, day, seed):
    """A forecast/analysis pair; returns the error samples (e_u, e_v) over the common sea
    points and times, as the float32 files hold them."""
    f_times = unix(day) + 3600.0 * np.arange(25)
    a_times = unix(day) + 3600.0 * np.arange(6, 31)
    fu, fv = field(f_times, phase=0.7 * day)
    au, av = field(a_times, phase=0.7 * day)
    au, av = perturbed(au, av, seed, ERROR)
    run = "2024-05-%02d 00:00:00" % day
    fu, fv = write(os.path.join(out_dir, stem + "_forecast.nc"), f_times, fu, fv, run=run)
    au, av = write(os.path.join(out_dir, stem + "_analysis.nc"), a_times, au, av, run=run)
    fu, fv = fu[6:], fv[6:]  # forecast hours 6..24 = analysis hours 6..24 (its first 19)
    au, av = au[:19], av[:19]
    ok = np.isfinite(fu) & np.isfinite(fv) & np.isfinite(au) & np.isfinite(av)
    return (fu - au)[ok], (fv - av)[ok]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)

    # --- the ensemble -----------------------------------------------------------------------
    times = unix(32) + 3600.0 * np.arange(49)  # 2024-06-01T00Z
    u, v = field(times, phase=0.0)
    fu, fv = write(os.path.join(out, "forecast.nc"), times, u, v)
    dev_u, dev_v = [], []
    for k in range(1, MEMBERS + 1):
        mu, mv = perturbed(u, v, 1000 + k, SPREAD)
        if k == 3:
            mu[:, :, 2, 10] = np.nan
            mv[:, :, 2, 10] = np.nan
        mu, mv = write(os.path.join(out, "member%02d.nc" % k), times, mu, mv)
        dev_u.append(np.abs(mu - fu))
        dev_v.append(np.abs(mv - fv))
    dev_u, dev_v = np.array(dev_u), np.array(dev_v)
    tu, tv = perturbed(u, v, 2001, SPREAD)
    write(os.path.join(out, "truth01.nc"), times, tu, tv)
    with np.errstate(invalid="ignore"):
        q90_u = np.quantile(dev_u, 0.9, axis=0)
        q90_v = np.quantile(dev_v, 0.9, axis=0)
    with netCDF4.Dataset(os.path.join(out, "expected_ensemble.nc"), "w") as nc:
        for n, name in enumerate(("time", "depth", "latitude", "longitude")):
            nc.createDimension(name, fu.shape[n])
        for name, values in (("env_u", dev_u.max(axis=0)), ("env_v", dev_v.max(axis=0)),
                             ("q90_u", q90_u), ("q90_v", q90_v)):
            var = nc.createVariable(name, "f8", ("time", "depth", "latitude", "longitude"),
                                    zlib=True, complevel=1)
            var.set_auto_maskandscale(False)
            var[:] = values  # NaN stays NaN

    # --- calibration pairs and held-out pairs ---------------------------------------------------
    cal = [pair(out, "pair%d" % n, 20 + n, 3000 + n) for n in (1, 2, 3)]
    hold = [pair(out, "holdout%d" % n, 25 + n, 4000 + n) for n in (1, 2)]
    e_u = np.concatenate([c[0] for c in cal])
    e_v = np.concatenate([c[1] for c in cal])
    h_u = np.concatenate([h[0] for h in hold])
    h_v = np.concatenate([h[1] for h in hold])
    expected = {"members": MEMBERS, "spread_mps": SPREAD, "error_sigma_mps": ERROR,
                "calibration": {"pairs": 3, "samples": int(e_u.size)},
                "holdout": {"pairs": 2, "samples": int(h_u.size)}}
    for q in (0.95, 0.9):
        bu = float(np.quantile(np.abs(e_u), q))
        bv = float(np.quantile(np.abs(e_v), q))
        expected["calibration"]["q%02d" % round(100 * q)] = {"u": bu, "v": bv}
        expected["holdout"]["q%02d" % round(100 * q)] = {
            "coverage_u": float(np.mean(np.abs(h_u) <= bu)),
            "coverage_v": float(np.mean(np.abs(h_v) <= bv)),
            "coverage_both": float(np.mean((np.abs(h_u) <= bu) & (np.abs(h_v) <= bv)))}

    # --- error cases -----------------------------------------------------------------------------
    mu, mv = perturbed(u, v, 1001, SPREAD)
    write(os.path.join(out, "member_bad_grid.nc"), times, mu, mv, lat=LAT + 1.0 / 24.0)
    f_times = unix(21) + 3600.0 * np.arange(40, 65)
    au, av = field(f_times, phase=0.7 * 21)
    write(os.path.join(out, "analysis_no_common.nc"), f_times, au, av)
    with netCDF4.Dataset(os.path.join(out, "not_a_forecast.nc"), "w") as nc:
        nc.createDimension("latitude", len(LAT))
        nc.createDimension("longitude", len(LON))
        var = nc.createVariable("thetao", "f4", ("latitude", "longitude"))
        var.standard_name = "sea_water_potential_temperature"
        var.units = "degrees_C"
        var[:] = 15.0

    with open(os.path.join(out, "expected.json"), "w") as f:
        json.dump(expected, f, indent=2)
    print(json.dumps(expected, indent=2))


if __name__ == "__main__":
    main()
