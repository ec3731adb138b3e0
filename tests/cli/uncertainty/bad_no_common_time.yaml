# Issue 13, bad input: the second pair's analysis shares no time with its forecast (exit 2).
field:
  kind: forecast
  files: [forecast.nc]
vehicle: { speed: 0.5 }
uncertainty:
  current_mode: calibrated
  calibration:
    pairs:
      - { forecast: pair1_forecast.nc, analysis: pair1_analysis.nc }
      - { forecast: pair1_forecast.nc, analysis: analysis_no_common.nc }
domain:  { lon: [-73.9, -73.1], lat: [39.1, 39.65] }
graph:   { spacing: 3000, connectivity: 16 }
search:  { algorithm: RA*TVE }
mission:
  start: { lon: -73.8, lat: 39.3 }
  goal:  { lon: -73.2, lat: 39.5 }
  departure_time: "2024-06-01T02:00:00Z"
