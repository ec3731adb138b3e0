# A geographic mission: the New Jersey shelf crossing of config/examples/nj_shelf_hycom.yaml
# (0.3 m/s glider, RZA*TVE, three dive profiles) from a HYCOM-layout forecast. A day in, a
# Copernicus-layout forecast run arrives; the glider surfaces every 12 hours for a GPS fix and a
# battery reading, has the energy it needs, and reaches the goal.
#
# The forecast files are synthetic and written by the build (target example_forecasts):
#   cmake --build build --target example_forecasts
#   meander scenario config/scenarios/nj_shelf_hycom.yaml --out out/scenario_nj
#
# Times are seconds after mission.departure_time (2024-06-01T06:00Z) or UTC text. Every key:
# docs/scenarios.md.
name: NJ shelf, HYCOM then a Copernicus run -> goal

mission:
  file: ../examples/nj_shelf_hycom.yaml
  override:
    runtime: { threads: 2 }
    graph: { spacing: 3000 }          # metres; the example's 2000 m takes twice as long per replan
    energy:
      hotel_w: 0.75
      pump_j_per_dive: 100
      dive_depth_m: 100
      vertical_speed_mps: 0.15       # 0.825 W: about 64 Wh for the 77 h worst-case crossing
      reserve_wh: 100
      fallback: { lon: -74.0, lat: 39.4 }   # recovery off Tuckerton

# The glider really moves in the forecast's currents 5 % stronger (inside the 10 % uncertainty).
truth:
  field: mission
  scale: 1.05

simulation:
  step: 120                    # s
  end_time: "2024-06-04T18:00:00Z"
  surface_period: 43200        # a GPS fix and a battery reading every 12 h
  battery_wh: 220

timeline:
  - at: 0
    forecast: mission          # the HYCOM file the mission names
  - at: "2024-06-02T06:00:00Z"
    forecast: { files: [../examples/forecasts/nj_shelf_copernicus.nc] }
    label: copernicus run
