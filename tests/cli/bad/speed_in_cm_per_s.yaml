# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# A geographic mission whose glider speed was given in cm/s (issue 10). The speed is checked
# when the file is parsed, before the forecast file (absent here) would be read.
field:   { kind: forecast, files: [absent.nc] }
vehicle: { speed: 30 }
domain:  { lon: [8.1, 8.9], lat: [43.1, 43.7] }
graph:   { spacing: 2000 }
mission: { start: { lon: 8.2, lat: 43.4 }, goal: { lon: 8.8, lat: 43.4 }, departure_time: "2025-03-11T00:00:00Z" }
