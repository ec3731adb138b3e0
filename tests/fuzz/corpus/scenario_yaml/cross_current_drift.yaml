# A glider planned on a forecast of a weak northward current meets a much stronger one: near the
# start the cross current exceeds its speed, it cannot hold its track and drifts north (a
# status in the log, not an error) until the current eases further east. Surfacing fixes replan
# from wherever it was carried; at t=4 a forecast with the real current arrives.
#
#   meander scenario config/scenarios/cross_current_drift.yaml --out out/scenario_drift
#
# Ends at the goal, with the drift in the log. No energy section: no battery. Every key:
# docs/scenarios.md.
name: strong cross current, drift, then the goal

mission:
  override:                                  # no file: the whole mission is here
    field:       { kind: uniform, u: 0, v: 0.1 }
    vehicle:     { speed: 0.5 }
    uncertainty: { current: 0.05, speed: 0.05 }
    domain:      { x: [0, 10], y: [-3, 4] }
    graph:       { spacing: 0.25, connectivity: 16 }
    search:      { algorithm: RZA*TVE }
    mission:     { start: [1, 0], goal: [9, 0] }

# The real current: northward 0.6 at the start (x = 1), easing by 0.1 per length unit eastward.
truth:
  field: { kind: linear, v0: 0.7, dv_dx: -0.1 }

simulation:
  step: 0.05
  end_time: 60
  surface_period: 2

timeline:
  - at: 0
    forecast: mission
  - at: 4
    forecast: { kind: linear, v0: 0.7, dv_dx: -0.1 }
    label: forecast with the real current
