#!/usr/bin/env python3
"""Writes a ROMS-layout forecast (issue 11) sampling a known analytic current, with
python3-netcdf4 and numpy, independently of Meander's reader (config/roms_forecast.cpp).

usage: write_roms_forecast.py OUT.nc [--vtransform 1|2]

The grid: 46 x 36 rho points 2 km apart whose xi axis points 30 degrees north of east (angle =
pi/6), laid out as a rotated rectangle in a Mercator plane about (73.8 W, 39.4 N), so the grid
is orthogonal on the sphere and `angle` is exactly 30 degrees everywhere. Staggered (Arakawa C):
u on (eta_u, xi_u) = (36, 45) midway between rho columns, v on (eta_v, xi_v) = (35, 46). An
island of radius 6 km is land (mask_rho = 0, u/v _FillValue there). The bathymetry h deepens
from 60 m to 200 m along xi. 12 s-levels, Vtransform 2 (or 1), Vstretching 4 (theta_s 5,
theta_b 0.4, hc 20 m), a 0.3 m M2-like free surface, ocean_time every 3 h for 4 days from
2024-06-01T00:00Z.

The current, `current(lon, lat, depth_m, unix_s)` -> (east, north) m/s, is a uniform flow plus a
Gaussian eddy, times a depth profile 0.5 + 0.5 exp(-depth/30 m) (depth below the free surface),
growing linearly in time by 20 % over the 4 days. tests/cli/check_roms_route.py imports it to
re-fly a planned route.
"""
import math
import sys

import numpy as np

LON0, LAT0 = -73.8, 39.4
R_EARTH = 6371008.8
ANGLE = math.pi / 6.0
DX = 2000.0
L, M, N = 46, 36, 12
HC, THETA_S, THETA_B = 20.0, 5.0, 0.4
T0_UNIX = 1717200000.0  # 2024-06-01T00:00:00Z
NT, DT = 33, 3 * 3600.0
DAYS4 = 4 * 86400.0
M_PER_DEG = R_EARTH * math.pi / 180.0
ISLAND_X, ISLAND_Y, ISLAND_R = 22000.0, 50000.0, 6000.0


def local_xy(lon, lat):
    """East/north metres about (LON0, LAT0), equirectangular (for the analytic field only)."""
    return ((np.asarray(lon) - LON0) * math.cos(math.radians(LAT0)) * M_PER_DEG,
            (np.asarray(lat) - LAT0) * M_PER_DEG)


def current(lon, lat, depth_m, unix_s):
    x, y = local_xy(lon, lat)
    ue, vn = 0.15, 0.05
    xc, yc, rr, vmax = 10000.0, 75000.0, 15000.0, 0.2
    dx, dy = x - xc, y - yc
    g = np.exp(0.5 - (dx * dx + dy * dy) / (2 * rr * rr))
    # Cyclonic (counter-clockwise) eddy: tangential speed vmax at radius rr.
    ue = ue - vmax * dy / rr * g
    vn = vn + vmax * dx / rr * g
    prof = 0.5 + 0.5 * np.exp(-np.asarray(depth_m) / 30.0)
    amp = 1.0 + 0.2 * (np.asarray(unix_s) - T0_UNIX) / DAYS4
    return ue * prof * amp, vn * prof * amp


def band_average(lon, lat, top_m, bottom_m, unix_s, n=200):
    """The analytic current averaged over depths [top_m, bottom_m] (trapezoids, n intervals)."""
    d = np.linspace(top_m, bottom_m, n + 1)
    e, nn = current(lon, lat, d, unix_s)
    w = np.full(n + 1, 1.0)
    w[0] = w[-1] = 0.5
    return float(np.sum(w * e) / n), float(np.sum(w * nn) / n)


def grid_lonlat(xi, eta):
    """lon/lat of fractional grid index (xi, eta): a rotated rectangle in a Mercator plane."""
    k = R_EARTH * math.cos(math.radians(LAT0))
    x = xi * DX * math.cos(ANGLE) - eta * DX * math.sin(ANGLE)
    y = xi * DX * math.sin(ANGLE) + eta * DX * math.cos(ANGLE)
    y0 = k * math.log(math.tan(math.pi / 4 + math.radians(LAT0) / 2))
    lon = LON0 + np.degrees(x / k)
    lat = np.degrees(2 * np.arctan(np.exp((y0 + y) / k)) - math.pi / 2)
    return lon, lat


def stretching4(s):
    c = (1 - np.cosh(THETA_S * s)) / (np.cosh(THETA_S) - 1)
    return (np.exp(THETA_B * c) - 1) / (1 - math.exp(-THETA_B))


def z_of(vtransform, s, cs, h, zeta):
    """ROMS wiki Vertical S-coordinate; s, cs over levels (leading axis), h and zeta 2-D."""
    s = s[:, None, None]
    cs = cs[:, None, None]
    if vtransform == 1:
        s0 = HC * s + (h - HC) * cs
        return s0 + zeta * (1 + s0 / h)
    s0 = (HC * s + h * cs) / (HC + h)
    return zeta + (zeta + h) * s0


def bathymetry(xi):
    return 60.0 + 140.0 * np.clip(xi / (L - 1), 0.0, 1.0)


def zeta_at(unix_s):
    return 0.3 * math.sin(2 * math.pi * (unix_s - T0_UNIX) / (12.42 * 3600.0))


def main():
    args = sys.argv[1:]
    if not args or len(args) not in (1, 3):
        sys.exit(__doc__)
    out = args[0]
    vtransform = 2
    if len(args) == 3:
        if args[1] != "--vtransform" or args[2] not in ("1", "2"):
            sys.exit(__doc__)
        vtransform = int(args[2])
    import netCDF4

    xi_r, eta_r = np.meshgrid(np.arange(L, dtype=float), np.arange(M, dtype=float))
    xi_u, eta_u = np.meshgrid(np.arange(L - 1) + 0.5, np.arange(M, dtype=float))
    xi_v, eta_v = np.meshgrid(np.arange(L, dtype=float), np.arange(M - 1) + 0.5)
    lon_r, lat_r = grid_lonlat(xi_r, eta_r)
    lon_u, lat_u = grid_lonlat(xi_u, eta_u)
    lon_v, lat_v = grid_lonlat(xi_v, eta_v)
    h_r = bathymetry(xi_r)
    h_u, h_v = bathymetry(xi_u), bathymetry(xi_v)
    xr, yr = local_xy(lon_r, lat_r)
    mask_r = np.where((xr - ISLAND_X) ** 2 + (yr - ISLAND_Y) ** 2 < ISLAND_R ** 2, 0.0, 1.0)
    mask_u = mask_r[:, :-1] * mask_r[:, 1:]
    mask_v = mask_r[:-1, :] * mask_r[1:, :]
    s_rho = (np.arange(N) - N + 0.5) / N
    cs_r = stretching4(s_rho)

    ds = netCDF4.Dataset(out, "w", format="NETCDF4")
    for name, n in (("xi_rho", L), ("eta_rho", M), ("xi_u", L - 1), ("eta_u", M), ("xi_v", L),
                    ("eta_v", M - 1), ("s_rho", N)):
        ds.createDimension(name, n)
    ds.createDimension("ocean_time", None)
    ds.type = "ROMS/TOMS history file (synthetic, Meander tests)"

    def var(name, dims, data, dtype="f8", **atts):
        fill = atts.pop("_FillValue", None)
        v = ds.createVariable(name, dtype, dims, fill_value=fill)
        for k, a in atts.items():
            setattr(v, k, a)
        if data is not None:
            v[:] = data
        return v

    var("Vtransform", (), vtransform, "i4", long_name="vertical terrain-following transformation equation")
    var("Vstretching", (), 4, "i4", long_name="vertical terrain-following stretching function")
    var("theta_s", (), THETA_S)
    var("theta_b", (), THETA_B)
    var("hc", (), HC, units="meter", long_name="S-coordinate parameter, critical depth")
    var("s_rho", ("s_rho",), s_rho, long_name="S-coordinate at RHO-points", valid_min=-1.0, valid_max=0.0,
        positive="up", standard_name="ocean_s_coordinate_g2" if vtransform == 2 else "ocean_s_coordinate_g1",
        formula_terms="s: s_rho C: Cs_r eta: zeta depth: h depth_c: hc")
    var("Cs_r", ("s_rho",), cs_r, long_name="S-coordinate stretching curves at RHO-points")
    var("h", ("eta_rho", "xi_rho"), h_r, units="meter", long_name="bathymetry at RHO-points")
    var("angle", ("eta_rho", "xi_rho"), np.full((M, L), ANGLE), units="radians",
        long_name="angle between XI-axis and EAST")
    var("mask_rho", ("eta_rho", "xi_rho"), mask_r, long_name="mask on RHO-points", flag_values=[0.0, 1.0],
        flag_meanings="land water")
    var("mask_u", ("eta_u", "xi_u"), mask_u)
    var("mask_v", ("eta_v", "xi_v"), mask_v)
    for g, lo, la in (("rho", lon_r, lat_r), ("u", lon_u, lat_u), ("v", lon_v, lat_v)):
        var("lon_" + g, ("eta_" + g, "xi_" + g), lo, units="degree_east", standard_name="longitude")
        var("lat_" + g, ("eta_" + g, "xi_" + g), la, units="degree_north", standard_name="latitude")
    times = np.arange(NT) * DT
    var("ocean_time", ("ocean_time",), times, units="seconds since 2024-06-01 00:00:00",
        calendar="gregorian", long_name="time since initialization")
    zv = var("zeta", ("ocean_time", "eta_rho", "xi_rho"), None, "f4", units="meter", _FillValue=np.float32(1e37),
             long_name="free-surface", coordinates="lon_rho lat_rho ocean_time")
    uv = var("u", ("ocean_time", "s_rho", "eta_u", "xi_u"), None, "f4", units="meter second-1",
             _FillValue=np.float32(1e37), long_name="u-momentum component",
             coordinates="lon_u lat_u s_rho ocean_time")
    vv = var("v", ("ocean_time", "s_rho", "eta_v", "xi_v"), None, "f4", units="meter second-1",
             _FillValue=np.float32(1e37), long_name="v-momentum component",
             coordinates="lon_v lat_v s_rho ocean_time")
    ca, sa = math.cos(ANGLE), math.sin(ANGLE)
    for k, t in enumerate(times):
        unix = T0_UNIX + t
        zeta = zeta_at(unix)
        zr = np.full((M, L), zeta)
        zv[k] = np.ma.masked_where(mask_r == 0, zr)
        zu = z_of(vtransform, s_rho, cs_r, h_u, zeta)   # (N, M, L-1), z up
        zvv = z_of(vtransform, s_rho, cs_r, h_v, zeta)
        eu, nu = current(lon_u[None], lat_u[None], zeta - zu, unix)
        ev, nv = current(lon_v[None], lat_v[None], zeta - zvv, unix)
        u_xi = eu * ca + nu * sa
        v_eta = -ev * sa + nv * ca
        uv[k] = np.ma.masked_where(np.broadcast_to(mask_u == 0, u_xi.shape), u_xi)
        vv[k] = np.ma.masked_where(np.broadcast_to(mask_v == 0, v_eta.shape), v_eta)
    ds.close()
    print("wrote %s (ROMS layout, %d x %d rho points, %d s-levels, Vtransform %d, %d times)"
          % (out, L, M, N, vtransform, NT))


if __name__ == "__main__":
    main()
