#!/usr/bin/python3
"""Checks the forecast block of a `meander plan` route.json (issue 11,
tests/cli/provider_cli_tests.cmake): the file is strict UTF-8 JSON, every text of the block is
free of control characters, the provider is at most 160 bytes, and it reads as expected.

usage: check_route_provider.py ROUTE.json (--provider TEXT | --prefix TEXT) [--warning TEXT]
"""
import json
import sys


def texts(value):
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for k, v in value.items():
            yield k
            yield from texts(v)
    elif isinstance(value, list):
        for v in value:
            yield from texts(v)


def main():
    args = sys.argv[1:]
    if len(args) not in (3, 5) or args[1] not in ("--provider", "--prefix"):
        sys.exit(__doc__)
    with open(args[0], encoding="utf-8", errors="strict") as f:
        fc = json.load(f)["forecast"]
    print(json.dumps(fc, indent=2))
    for t in texts(fc):
        assert not any(ord(c) < 0x20 or 0x7f <= ord(c) <= 0x9f for c in t), repr(t)
    p = fc["provider"]
    assert len(p.encode("utf-8")) <= 160, len(p.encode("utf-8"))
    if args[1] == "--provider":
        assert p == args[2], (p, args[2])
    else:
        assert p.startswith(args[2]), (p, args[2])
    for v in fc["provider_attributes"].values():
        assert len(v.encode("utf-8")) <= 256, len(v.encode("utf-8"))
    if len(args) == 5:
        assert args[3] == "--warning", __doc__
        assert any(args[4] in w for w in fc["warnings"]), fc["warnings"]
    else:
        assert fc["warnings"] == [], fc["warnings"]


if __name__ == "__main__":
    main()
