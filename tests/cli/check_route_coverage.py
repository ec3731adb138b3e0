#!/usr/bin/env python3
"""Checks route.json's coverage block of a plan that leans on a held last slice (issue 10,
tests/cli/sanity_cli_tests.cmake).

usage: check_route_coverage.py ROUTE.json LAST_UTC MIN_HELD_AFTER_H
"""
import json
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        c = json.load(f)["coverage"]
    print(json.dumps(c, indent=2))
    assert c["leans_on_held_slice"] is True, c
    assert c["forecast_last_utc"] == sys.argv[2], c
    assert c["held_before_s"] == 0, c
    assert c["held_after_s"] > float(sys.argv[3]) * 3600.0, c
    held_h = "%.1f h" % (c["held_after_s"] / 3600.0)
    expected = ("WARNING: the route leans on the forecast's last slice held " + held_h +
                " past its end (" + sys.argv[2] + ")")
    assert c["warning"].startswith(expected), (c["warning"], expected)


if __name__ == "__main__":
    main()
