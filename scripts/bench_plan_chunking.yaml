# The whole-plan benchmark of scripts/bench_plan_chunking.sh (issue 11): a geographic mission
# over a 4 x 3 degree box (70.5..66.5 W, 38.25..41.25 N) of the Copernicus-layout benchmark
# files of scripts/bench_forecast_read.py (4.5 x 6 degrees at 1/12 degree, 12 depths down to
# 18.5 m, 480 hourly times from 2024-03-28T00Z; land west of a diagonal, currents up to
# 0.6 m/s). The script copies this file next to cop_good.nc (chunks (1,12,55,73)) and, with the
# file name changed, cop_bad.nc (chunks (240,12,28,37)); everything else is the same plan.
# The currents are stronger than a glider's 0.3 m/s, so the vehicle is a fast one (0.6 m/s)
# with a narrow uncertainty box: the search must find a route for the timing to mean a plan.
field:
  kind: forecast
  files: [cop_good.nc]
  dive_profiles: [[0, 5]]
vehicle:     { speed: 0.6 }                    # m/s through water
uncertainty: { current: 0.05, speed: 0.02 }    # relative
domain:      { lon: [-70.5, -66.5], lat: [38.25, 41.25] }
graph:       { spacing: 5000, connectivity: 16 }   # metres: 71 x 67 vertices
search:      { algorithm: RZA*TVE, dphi_max_deg: 30 }
cost:        { max_substep_time_fraction: 2 }
robust:      { start_time_spacing_fraction: 2 }
mission:
  start: { lon: -69.0, lat: 39.0 }
  goal:  { lon: -67.0, lat: 40.8 }
  departure_time: "2024-03-30T00:00:00Z"
