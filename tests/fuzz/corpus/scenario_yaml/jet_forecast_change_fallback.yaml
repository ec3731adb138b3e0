# The paper's meandering-jet mission (config/examples/jet_sp1.yaml, RZA*TVE, 5 % error bounds)
# flown by a simulated glider through the actor runtime. Half-way a new forecast arrives, then
# a battery reading shows a sudden loss (a failed cell): the energy left minus the reserve no
# longer covers the plan, and the runtime diverts the glider to the recovery point.
#
#   meander scenario config/scenarios/jet_forecast_change_fallback.yaml --out out/scenario_a
#
# Ends at the fallback. Every key: docs/scenarios.md.
name: jet, forecast change and a battery drop -> fallback

mission:
  file: ../examples/jet_sp1.yaml
  override:
    runtime: { threads: 2 }
    energy:
      hotel_w: 0.75               # W
      pump_j_per_dive: 100        # J per dive cycle
      dive_depth_m: 100
      vertical_speed_mps: 0.15    # 0.825 W in all
      reserve_wh: 100
      seconds_per_time_unit: 10000  # the jet's frame: 10 km length units at 1 m/s -> 2.29 Wh per time unit
      fallback: { x: 5, y: -3.5 }   # the recovery point, south of the jet

# The glider really moves in a jet slightly unlike the first forecast: a larger meander, and
# currents 3 % stronger (inside the mission's 5 % uncertainty).
truth:
  field: { B0: 1.3, epsilon: 0.33 }
  scale: 1.03

simulation:
  step: 0.02             # time units
  end_time: 25
  surface_period: 2      # a GPS fix and a battery reading every 2 time units
  battery_wh: 140        # 100 Wh reserve + about 29 Wh for the whole crossing + 11 Wh margin

timeline:
  - at: 0
    forecast: mission    # the mission's own jet: the plan the glider starts with
  - at: 3
    forecast: { B0: 1.3, epsilon: 0.33 }   # a better forecast (the truth's meander)
    label: forecast run 2
  - at: 5
    battery: 112         # a failed cell: 12 Wh above the reserve, the rest of the crossing needs more
