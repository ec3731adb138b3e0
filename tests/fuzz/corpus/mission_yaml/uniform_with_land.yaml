# A fixture with a known answer and land: a steady uniform eastward current of 0.2 and an island
# between start and goal. The route must go around the island; without it the travel time
# would be distance / (speed + 0.2) = 8 / 0.7.
#
#   meander plan --config config/examples/uniform_with_land.yaml --out out/uniform_with_land

field:
  kind: uniform
  u: 0.2                  # eastward current (velocity units)
  v: 0.0

vehicle:
  speed: 0.5

domain:
  x: [0, 10]
  y: [-4, 4]

graph:
  spacing: 0.25
  connectivity: 16
  forbidden:              # land: grid cells whose centre lies inside are never crossed
    - { x: [4, 6], y: [-1.5, 1.5] }

search:
  algorithm: A*TVE        # nominal: uncertainty is absent

mission:
  start: [1, 0]
  goal: [9, 0]
