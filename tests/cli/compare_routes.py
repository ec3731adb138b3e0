#!/usr/bin/env python3
"""Checks that two `meander plan` output folders hold the same route: route.json equal but for
wall_time_s and refinement.wall_s (clocks) and the files and label of its forecast block, and
route.csv, goto_l10.ma and moos_points.txt byte for byte (none of them names the forecast files). Used by tests/cli/split_cli_tests.cmake to show
that a forecast split in u and v files (or written across its longitude seam) plans exactly as
the joined (seamless) file does.

usage: compare_routes.py OUT_A OUT_B
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = sys.argv[1:]
    with open(os.path.join(a, "route.json")) as fa, open(os.path.join(b, "route.json")) as fb:
        ra, rb = json.load(fa), json.load(fb)
    for r in (ra, rb):
        r.pop("wall_time_s", None)
        if isinstance(r.get("refinement"), dict):
            r["refinement"].pop("wall_s", None)  # the refinement's own clock
        # The forecast block names the files (and so differs between a split pair and its
        # joined file); everything else in it must agree.
        f = r.get("forecast")
        if isinstance(f, dict):
            f.pop("files", None)
            f.pop("label", None)
    if ra != rb:
        diff = [k for k in sorted(set(ra) | set(rb)) if ra.get(k) != rb.get(k)]
        sys.exit("route.json differs in %s: %s vs %s" % (", ".join(diff), a, b))
    if ra.get("status") != "found":
        sys.exit("%s: status %s, not a found route" % (a, ra.get("status")))
    for name in ("route.csv", "goto_l10.ma", "moos_points.txt"):
        with open(os.path.join(a, name), "rb") as fa, open(os.path.join(b, name), "rb") as fb:
            if fa.read() != fb.read():
                sys.exit("%s differs: %s vs %s" % (name, a, b))
    t = ra.get("arrival_time") or {}
    print("same route: %d waypoints, arrival %s .. %s (%s and %s)"
          % (len(ra["waypoints"]), t.get("min_utc"), t.get("max_utc"), a, b))


if __name__ == "__main__":
    main()
