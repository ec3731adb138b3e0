# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# mission.start lies inside a keep-out zone that is closed at the departure.
field:   { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 0.5 }
domain:  { x: [0, 10], y: [-4, 4] }
graph:
  spacing: 0.5
  connectivity: 8
  keep_out: [ { name: range, x: [0, 2, 2, 0], y: [-4, -4, -2, -2], closed: [{ from: -1, to: 5 }] } ]
mission: { start: [1, -3], goal: [9, 3] }
