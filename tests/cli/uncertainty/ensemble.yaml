# Issue 13: a mission whose current box comes from an ensemble (tests/cli/uncertainty_cli_tests.cmake).
# The files are written next to this mission (a copy in the build tree) by
# tests/data/write_uncertainty_data.py; forecast.nc is the control run planned on, member01..08
# its members (control + known perturbations).
field:
  kind: forecast
  files: [forecast.nc]
vehicle: { speed: 0.5 }
uncertainty:
  current_mode: ensemble
  ensemble:
    members: [member01.nc, member02.nc, member03.nc, member04.nc,
              member05.nc, member06.nc, member07.nc, member08.nc]
    statistic: envelope
domain:  { lon: [-73.9, -73.1], lat: [39.1, 39.65] }
graph:   { spacing: 3000, connectivity: 16 }
search:  { algorithm: RA*TVE }
mission:
  start: { lon: -73.8, lat: 39.3 }
  goal:  { lon: -73.2, lat: 39.5 }
  departure_time: "2024-06-01T02:00:00Z"
