#!/usr/bin/env python3
"""Checks scan.csv's graph columns (issue 14, tests/cli/operator_cli_tests.cmake): every found
departure has the graph route's worst case beside the published one; a refined route that
replaced it is strictly earlier (the refinement never publishes a later route), and one that
did not leaves the two equal.

usage: check_scan_csv.py SCAN.csv MIN_ROWS
"""
import csv
import math
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= int(sys.argv[2]), "%d rows" % len(rows)
    assert list(rows[0].keys())[-2:] == ["graph_travel_time", "refined"], list(rows[0].keys())
    replaced = 0
    for r in rows:
        assert r["refined"] in ("true", "false"), r
        if r["status"] != "found":
            assert r["refined"] == "false", r
            continue
        t, g = float(r["travel_time"]), float(r["graph_travel_time"])
        assert math.isfinite(t) and math.isfinite(g), r
        if r["refined"] == "true":
            replaced += 1
            assert t < g, r
        else:
            assert t == g, r
        print("%s: travel %.6f, graph %.6f, refined %s" % (r["depart"], t, g, r["refined"]))
    # The embedded jet mission: the refinement improves every departure's route.
    assert replaced == len(rows), "%d of %d rows refined" % (replaced, len(rows))


if __name__ == "__main__":
    main()
