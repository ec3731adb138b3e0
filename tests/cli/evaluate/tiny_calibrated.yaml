# A tiny study on a calibrated mission (tests/cli/evaluate_cli.sh): the NJ shelf forecast,
# bounds calibrated on 2 fields of an error model averaged along 10 km in 10 h, one 13 km
# crossing flown through 2 held-out truths of the same model.
name: tiny calibrated
mission:
  override:
    field:
      kind: forecast
      files: [../../../config/examples/forecasts/nj_shelf_hycom.nc]
    vehicle: { speed: 0.3 }
    uncertainty:
      current_mode: calibrated
      speed: 0.01
      calibration:
        coverage: 0.95
        method: conformal
        window: { length_km: 10, time_h: 10 }
        error_model: { rms: 0.006, length_scale_km: 10, time_scale_h: 12, realisations: 2, holdout: 1, seed: 1 }
    domain: { lon: [-74.3, -73.7], lat: [39.1, 39.6] }
    graph: { spacing: 3000, connectivity: 16 }
    search: { algorithm: RA*TVE }
    mission:
      start: { lon: -74.10, lat: 39.35 }
      goal: { lon: -73.95, lat: 39.35 }
      departure_time: "2024-06-01T06:00:00Z"
    runtime: { threads: 1 }
truth: { kind: error_field, rms: [0.006], length_scale_km: 10, time_scale_h: 12, realisations: 2, seed: 1 }
strategies: [robust_static]
simulation: { step: 120, arrival_tolerance: 100, end_time: "2024-06-03T00:00:00Z", surface_period: 21600 }
