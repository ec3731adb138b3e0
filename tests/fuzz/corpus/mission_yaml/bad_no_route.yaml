# CLI fixture: a wall of land across the whole domain between start and goal. Valid input with
# no route: `meander plan` exits 3.
field:   { kind: uniform, u: 0, v: 0 }
vehicle: { speed: 0.5 }
domain:  { x: [0, 10], y: [0, 4] }
graph:
  spacing: 0.5
  connectivity: 8
  forbidden:
    - { x: [4.2, 5.8], y: [-1, 5] }
search:  { algorithm: A*TVE }
mission: { start: [1, 2], goal: [9, 2] }
