# Issue 13: a mission whose current box is calibrated from past forecast/analysis pairs
# (tests/cli/uncertainty_cli_tests.cmake); files by tests/data/write_uncertainty_data.py.
field:
  kind: forecast
  files: [forecast.nc]
vehicle: { speed: 0.5 }
uncertainty:
  current_mode: calibrated
  calibration:
    coverage: 0.95
    pairs:
      - { forecast: pair1_forecast.nc, analysis: pair1_analysis.nc }
      - { forecast: pair2_forecast.nc, analysis: pair2_analysis.nc }
      - { forecast: pair3_forecast.nc, analysis: pair3_analysis.nc }
    holdout:
      - { forecast: holdout1_forecast.nc, analysis: holdout1_analysis.nc }
      - { forecast: holdout2_forecast.nc, analysis: holdout2_analysis.nc }
domain:  { lon: [-73.9, -73.1], lat: [39.1, 39.65] }
graph:   { spacing: 3000, connectivity: 16 }
search:  { algorithm: RA*TVE }
mission:
  start: { lon: -73.8, lat: 39.3 }
  goal:  { lon: -73.2, lat: 39.5 }
  departure_time: "2024-06-01T02:00:00Z"
