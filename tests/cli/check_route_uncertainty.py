#!/usr/bin/env python3
"""Checks route.json's derived uncertainty (issue 13, tests/cli/uncertainty_cli_tests.cmake):
problem.uncertainty.derived of a plan on current_mode ensemble or calibrated, and prints the
figures with the arrival interval's width against the trip (docs/uncertainty.md).

usage: check_route_uncertainty.py ROUTE.json ensemble|calibrated
"""
import json
import sys


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("ensemble", "calibrated"):
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        route = json.load(f)
    unc = route["problem"]["uncertainty"]
    d = unc["derived"]
    print(json.dumps(unc, indent=2))
    assert route["status"] == "found", route["status"]
    assert d["kind"] == sys.argv[2], d
    assert d["samples"] > 1000, d
    if d["kind"] == "ensemble":
        assert unc["current_mode"] == "forecast" and unc["current_u"] == 1 and unc["current_v"] == 1, unc
        assert d["members"] == 8 and d["statistic"] == "envelope" and d["level"] == 1, d
        for c in ("u", "v"):
            assert 0.0 < d["median_half_width_%s_mps" % c] <= d["max_half_width_%s_mps" % c] < 0.5, d
        assert d["land_points"] > 0, d  # member03 misses a column
    else:
        assert unc["current_mode"] == "absolute", unc
        assert unc["current_u"] == d["current_u_mps"] and unc["current_v"] == d["current_v_mps"], (unc, d)
        assert d["pairs"] == 3 and d["coverage_target"] == 0.95, d
        # N(0, 0.1) errors: the 95 % bound is near 1.96 sigma; held out it covers about 95 %.
        for c in ("u", "v"):
            assert abs(d["current_%s_mps" % c] - 0.196) < 0.015, d
            assert abs(d["holdout_coverage_" + c] - 0.95) < 0.02, d
        assert d["holdout_pairs"] == 2, d
    assert d["text"].startswith("uncertainty "), d
    a = route["arrival_time"]
    depart = route["departure_time"]
    width = a["max"] - a["min"]
    trip = 0.5 * (a["max"] + a["min"]) - depart
    print("arrival interval %.0f s wide, trip %.0f s: %.1f %% of the trip" % (width, trip, 100.0 * width / trip))


if __name__ == "__main__":
    main()
