# The jet mission of jet_forecast_change_fallback.yaml with a healthy battery: the same forecast
# change, readings at every surfacing, enough energy throughout, and the glider reaches the goal.
#
#   meander scenario config/scenarios/jet_forecast_change_goal.yaml --out out/scenario_b
#
# Ends at the goal. Every key: docs/scenarios.md.
name: jet, forecast change, enough energy -> goal

mission:
  file: ../examples/jet_sp1.yaml
  override:
    runtime: { threads: 2 }
    energy:
      hotel_w: 0.75
      pump_j_per_dive: 100
      dive_depth_m: 100
      vertical_speed_mps: 0.15
      reserve_wh: 100
      seconds_per_time_unit: 10000
      fallback: { x: 5, y: -3.5 }

truth:
  field: { B0: 1.3, epsilon: 0.33 }
  scale: 1.03

simulation:
  step: 0.02
  end_time: 25
  surface_period: 2
  battery_wh: 180

timeline:
  - at: 0
    forecast: mission
  - at: 3
    forecast: { B0: 1.3, epsilon: 0.33 }
    label: forecast run 2
  - at: 5
    battery: 165         # a reading a little below the simulated level: still plenty
