# A goto cap of 2 (start and goal only) on the keep-out example: the straight shortcut crosses
# the wind lease, so the cap cannot be met clear of it: exit 2 naming outputs.goto_max_waypoints.
# The New Jersey shelf crossing of nj_shelf_hycom.yaml with keep-out zones: an (illustrative)
# offshore wind lease read from a GeoJSON file, kept clear by 1 km, and a naval exercise area
# closed on the first two days of the mission. The forecast file is the one the build writes:
#   meander forecast synth --kind nj-shelf --layout hycom --out config/examples/../../config/examples/forecasts/nj_shelf_hycom.nc
field:
  kind: forecast
  files: [../../config/examples/forecasts/nj_shelf_hycom.nc]
  dive_profiles: [[0, 15], [0, 30], [0, 60]]   # depth bands (m); each leg flies the fastest
vehicle:     { speed: 0.3 }                    # m/s through water
uncertainty: { current: 0.1, speed: 0.05 }     # relative: 10 % of each current component, 5 % speed
domain:      { lon: [-74.5, -72.9], lat: [38.8, 39.8] }
graph:
  spacing: 2000                                # metres
  connectivity: 16
  keep_out:
    - file: ../../config/examples/zones/nj_wind_lease.geojson        # WGS84 Polygon/MultiPolygon features
      buffer_m: 1000                           # keep 1 km off the lease boundary
    - name: Exercise area
      lon: [-74.02, -73.90, -73.90, -74.02]
      lat: [39.34, 39.34, 39.44, 39.44]
      closed: [{ from: "2024-06-01T00:00:00Z", to: "2024-06-03T00:00:00Z" }]
search:      { algorithm: RZA*TVE, dphi_max_deg: 30 }
cost:        { max_substep_time_fraction: 2 }
robust:      { start_time_spacing_fraction: 2 }
mission:
  start: { lon: -74.15, lat: 39.45 }
  goal:  { lon: -73.35, lat: 39.30 }
  departure_time: "2024-06-01T06:00:00Z"
outputs: { goto_max_waypoints: 2 }
