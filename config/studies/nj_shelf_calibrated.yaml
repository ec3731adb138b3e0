# The NJ shelf crossing planned with bounds calibrated on the error a route meets
# (current_mode calibrated, issue 13; docs/evaluation.md "Calibrated bounds at the trip level").
#
# The mission calibrates its current bounds on 20 fields of a random error model (sigma
# 0.006 m/s per component, L 10 km, T 12 h; docs/error_model.md) sampled on the forecast's grid
# and averaged along tracks of 30 km flown in 34 h (the shortest crossing's length and
# duration), at 95 % by the conformal quantile. The study then flies every crossing through
# truths of the same model, drawn with seeds no calibration field uses (held out), and its
# report shows the arrivals inside the first plan's interval against the 95 % target and the
# interval's width against the issue's 10 % of the trip. Measured (docs/evaluation.md): 60 of
# 60 arrivals inside, median width 8.1 % of the trip, 57 s on 2 cores (the 120 runs about 11 s
# of it; the rest loading, the calibration and the outputs).
#
# The speed bound is 1 % (the truth flies at exactly the nominal speed; the NJ example's 5 %
# alone would make about 10 % of width). The forecast file is written by the build:
#   cmake --build build --target example_forecasts
#   meander evaluate config/studies/nj_shelf_calibrated.yaml --out out/nj_shelf_calibrated --workers 2
name: NJ shelf crossing with calibrated bounds
mission:
  override:                           # the whole mission (config/examples/nj_shelf_hycom.yaml but the uncertainty)
    field:
      kind: forecast
      files: [../examples/forecasts/nj_shelf_hycom.nc]
      dive_profiles: [[0, 15], [0, 30], [0, 60]]
    vehicle: { speed: 0.3 }
    uncertainty:
      current_mode: calibrated
      speed: 0.01                     # relative: the glider's speed through water known to 1 %
      calibration:
        coverage: 0.95
        method: conformal             # the ceil((n + 1) q)-th smallest window
        window: { length_km: 30, time_h: 34 }
        error_model: { rms: 0.006, length_scale_km: 10, time_scale_h: 12, realisations: 20, holdout: 10, seed: 1 }
    domain: { lon: [-74.5, -72.9], lat: [38.8, 39.8] }
    graph: { spacing: 3000, connectivity: 16 }
    search: { algorithm: RZA*TVE, dphi_max_deg: 30 }
    cost: { max_substep_time_fraction: 2 }
    robust: { start_time_spacing_fraction: 2 }
    mission:
      start: { lon: -74.15, lat: 39.45 }
      goal: { lon: -73.35, lat: 39.30 }
      departure_time: "2024-06-01T06:00:00Z"
    runtime: { threads: 1 }
sample:
  count: 10
  start_box: { lon: [-74.2, -74.0], lat: [39.2, 39.5] }   # off the coast
  goal_box:  { lon: [-73.85, -73.6], lat: [39.1, 39.5] }  # mid-shelf
  min_distance_km: 25
  seed: 3
truth:
  kind: error_field
  rms: [0.006]                        # m/s per component: the calibrated model's
  length_scale_km: 10
  time_scale_h: 12
  realisations: 6                     # held-out truths per crossing
  seed: 1
strategies: [robust_static]
simulation:
  step: 120                           # s
  arrival_tolerance: 100              # m: waypoints and the goal count as reached within 100 m (the
                                      # default, half the 3 km spacing, arrives ~80 min early at 0.3 m/s)
  end_time: "2024-06-04T00:00:00Z"    # the forecast's end
  surface_period: 21600
