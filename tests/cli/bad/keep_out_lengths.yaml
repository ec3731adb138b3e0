# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# A keep-out ring whose x and y lists differ in length.
field:   { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 0.5 }
domain:  { x: [0, 10], y: [-4, 4] }
graph:   { spacing: 0.5, keep_out: [ { name: farm, x: [4, 6, 6, 4], y: [-1, -1, 1] } ] }
mission: { start: [1, -3], goal: [9, 3] }
