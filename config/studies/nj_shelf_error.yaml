# The New Jersey shelf crossing (config/examples/nj_shelf_hycom.yaml: 0.3 m/s glider, RZA*TVE
# with 10 % current and 5 % speed bounds, three dive profiles) under forecast error of 0.05,
# 0.1, 0.2 and 0.3 m/s RMS per component (shelf forecasts miss by 0.1-0.2 m/s), decorrelated
# over 30 km and 36 h. Four crossings of 25-50 km sampled on the shelf, every strategy, one truth each.
#
# The forecast file is synthetic and written by the build (target example_forecasts):
#   cmake --build build --target example_forecasts
#   meander evaluate config/studies/nj_shelf_error.yaml --out out/nj_shelf_error
#
# Every key: docs/evaluation.md.
name: NJ shelf crossing under forecast error
mission:
  file: ../examples/nj_shelf_hycom.yaml
  override:
    runtime: { threads: 1 }
    graph: { spacing: 3000 }          # metres, as the NJ scenario
sample:
  count: 4
  start_box: { lon: [-74.2, -74.0], lat: [39.2, 39.5] }   # off the coast
  goal_box:  { lon: [-73.85, -73.6], lat: [39.1, 39.5] }  # mid-shelf
  min_distance_km: 25
  seed: 3
truth:
  kind: error_field
  rms: [0.05, 0.1, 0.2, 0.3]          # m/s per component
  length_scale_km: 30
  time_scale_h: 36
  realisations: 1
  seed: 1
strategies: [robust_replan, nominal_replan, robust_static, nominal_static, straight, hindsight]
simulation:
  step: 120                           # s
  end_time: "2024-06-04T00:00:00Z"    # the forecast's end, 66 h after the departure
  surface_period: 21600               # a fix every 6 h
metrics:
  position_after_h: 12                # the box the first plan predicts 12 h ahead
