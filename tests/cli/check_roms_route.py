#!/usr/bin/env python3
"""Re-flies a route planned over the ROMS fixture through the analytic current it samples
(issue 11, tests/cli/roms_cli_tests.cmake).

usage: check_roms_route.py ROUTE.json SPEED_MPS

The current comes from tests/data/write_roms_forecast.py (`band_average` of `current` over each
leg's dive band), not from the file: the check covers the whole chain (de-staggering, rotation,
s-to-z, resampling, band averages, planning). Each leg is flown as the planner flies it: the
heading holds the ground track on the leg (the cross-leg current cancelled by the vehicle's
nominal speed through water, the rest along the leg), integrated with RK4 in 60 s steps from
the departure. Every waypoint's nominal arrival must lie inside the route's [t_min, t_max] for
that waypoint; prints the margins.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data"))
import write_roms_forecast as roms  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        route = json.load(f)
    speed = float(sys.argv[2])
    assert route["status"] == "found", route["status"]
    dep = route["departure_utc"]
    # departure as unix seconds (UTC, "YYYY-MM-DDThh:mm:ssZ")
    import calendar
    import time
    dep_unix = calendar.timegm(time.strptime(dep, "%Y-%m-%dT%H:%M:%SZ"))
    wps = route["waypoints"]
    t = 0.0
    worst_margin = float("inf")
    for k in range(1, len(wps)):
        a, b = wps[k - 1], wps[k]
        band = b["dive_band"]
        top, bottom = band["top_m"], band["bottom_m"]
        lat_m = 0.5 * (a["lat"] + b["lat"])
        kx = math.cos(math.radians(lat_m)) * roms.M_PER_DEG
        ex, ny = (b["lon"] - a["lon"]) * kx, (b["lat"] - a["lat"]) * roms.M_PER_DEG
        length = math.hypot(ex, ny)
        dx, dy = ex / length, ny / length

        def ground_speed(s, tt):
            lon = a["lon"] + (b["lon"] - a["lon"]) * s / length
            lat = a["lat"] + (b["lat"] - a["lat"]) * s / length
            ce, cn = roms.band_average(lon, lat, top, bottom, dep_unix + tt, n=80)
            along, cross = ce * dx + cn * dy, -ce * dy + cn * dx
            assert abs(cross) < speed, ("current across the leg beats the vehicle", k, cross)
            w = speed * math.sqrt(1.0 - (cross / speed) ** 2) + along
            assert w > 0.0, ("no progress on leg", k, w)
            return w

        s, h = 0.0, 60.0
        while True:
            k1 = ground_speed(s, t)
            k2 = ground_speed(min(s + 0.5 * h * k1, length), t + 0.5 * h)
            k3 = ground_speed(min(s + 0.5 * h * k2, length), t + 0.5 * h)
            k4 = ground_speed(min(s + h * k3, length), t + h)
            ds = h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
            if s + ds >= length:
                t += h * (length - s) / ds  # the last part of the step, linearly
                break
            s += ds
            t += h
        lo, hi = b["t_min"], b["t_max"]
        margin = min(t - lo, hi - t)
        worst_margin = min(worst_margin, margin)
        if not (lo <= t <= hi):
            sys.exit("waypoint %d: re-flown arrival %.1f s lies outside the route's [%.1f, %.1f]"
                     % (k, t, lo, hi))
    last = wps[-1]
    print("re-flown arrival %.1f s (%.3f h) inside [%.1f, %.1f] (%.3f .. %.3f h); "
          "smallest margin over %d waypoints %.1f s"
          % (t, t / 3600.0, last["t_min"], last["t_max"], last["t_min"] / 3600.0,
             last["t_max"] / 3600.0, len(wps) - 1, worst_margin))


if __name__ == "__main__":
    main()
