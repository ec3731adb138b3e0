# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# A relative error bound written as a percentage (20 for 20 %; issue 10).
field:   { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 0.5 }
uncertainty: { current: 20 }
domain:  { x: [0, 10], y: [-4, 4] }
graph:   { spacing: 0.5, connectivity: 8 }
mission: { start: [1, -3], goal: [9, 3] }
