# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# search.refine is a boolean (true: refine the graph route continuously, false: off).
field:   { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 0.5 }
domain:  { x: [0, 10], y: [-4, 4] }
graph:   { spacing: 0.5, connectivity: 8 }
search:  { refine: maybe }
mission: { start: [1, -3], goal: [9, 3] }
