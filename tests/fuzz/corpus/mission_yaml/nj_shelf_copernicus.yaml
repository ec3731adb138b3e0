# A glider crossing the New Jersey shelf from off Tuckerton towards the shelf break at 0.3 m/s,
# planned robustly through a Copernicus Marine-layout forecast (netCDF-4 floats, fill 1e20, hours since
# 1950-01-01, -180..180 longitudes). The forecast file is synthetic and deterministic: the build writes it with
#   meander forecast synth --kind nj-shelf --layout copernicus --out config/examples/forecasts/nj_shelf_copernicus.nc
field:
  kind: forecast
  files: [forecasts/nj_shelf_copernicus.nc]
  dive_profiles: [[0, 15], [0, 30], [0, 60]]   # depth bands (m); each leg flies the fastest
vehicle:     { speed: 0.3 }                    # m/s through water
uncertainty: { current: 0.1, speed: 0.05 }     # relative: 10 % of each current component, 5 % speed
domain:      { lon: [-74.5, -72.9], lat: [38.8, 39.8] }
graph:       { spacing: 2000, connectivity: 16 }   # metres
search:      { algorithm: RZA*TVE, dphi_max_deg: 30 }
# The forecast is hourly and linear in time between slices: sub-steps of up to 2 h change the
# travel time by 0.02 % against 6-minute sub-steps at 1/18 of the work, and, the field
# being FIFO, one extra start time every 2 h of departure interval is plenty (docs/forecasts.md).
cost:        { max_substep_time_fraction: 2 }
robust:      { start_time_spacing_fraction: 2 }
mission:
  start: { lon: -74.15, lat: 39.45 }
  goal:  { lon: -73.35, lat: 39.30 }
  departure_time: "2024-06-01T06:00:00Z"
outputs:     { goto_max_waypoints: 8, goto_wpt_dist_m: 100 }
