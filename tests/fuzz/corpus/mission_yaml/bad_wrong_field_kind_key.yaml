# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# B0 is a key of the meandering jet, not of a uniform field.
field:   { kind: uniform, u: 0.1, v: 0, B0: 1.2 }
vehicle: { speed: 0.5 }
domain:  { x: [0, 10], y: [-4, 4] }
graph:   { spacing: 0.5, connectivity: 8 }
mission: { start: [1, -3], goal: [9, 3] }
