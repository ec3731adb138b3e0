# Bad-input fixture for the CLI tests (tests/cli/cli_tests.cmake): exit code 2, reason on stderr.
# field.files names a text file, not a netCDF forecast.
field:   { kind: forecast, files: [corrupt.nc] }
vehicle: { speed: 0.3 }
domain:  { lon: [-74.5, -72.9], lat: [38.8, 39.8] }
graph:   { spacing: 2000, connectivity: 16 }
mission: { start: { lon: -74.15, lat: 39.45 }, goal: { lon: -73.35, lat: 39.30 }, departure_time: "2024-06-01T06:00:00Z" }
