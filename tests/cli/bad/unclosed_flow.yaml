# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# An unclosed flow map on line 4: the error must point at line 4, not at line 5 where the
# parser gives up (issue 10).
field:   { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 0.5
domain:  { x: [0, 10], y: [-4, 4] }
graph:   { spacing: 0.5, connectivity: 8 }
mission: { start: [1, -3], goal: [9, 3] }
