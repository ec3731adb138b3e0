# Issue 13, bad input: the second member is on another grid than the forecast (exit 2).
field:
  kind: forecast
  files: [forecast.nc]
vehicle: { speed: 0.5 }
uncertainty:
  current_mode: ensemble
  ensemble: { members: [member01.nc, member_bad_grid.nc] }
domain:  { lon: [-73.9, -73.1], lat: [39.1, 39.65] }
graph:   { spacing: 3000, connectivity: 16 }
search:  { algorithm: RA*TVE }
mission:
  start: { lon: -73.8, lat: 39.3 }
  goal:  { lon: -73.2, lat: 39.5 }
  departure_time: "2024-06-01T02:00:00Z"
