# The paper's benchmark (Eichhorn & Kremer, section IV): the meandering jet of equations (6)-(8),
# start position SP1 south of the jet, goal north of it, 5 % error variance on the current
# components and the vehicle speed, planned with RZA*TVE.
#
#   meander plan --config config/examples/jet_sp1.yaml --out out/jet_sp1
#
# All quantities are dimensionless. docs/config.md documents every key.

field:
  kind: meandering_jet
  B0: 1.2                 # mean meander amplitude
  epsilon: 0.3            # amplitude of the oscillation of B
  omega: 0.4              # angular frequency of the oscillation of B
  theta: 1.5707963        # phase of the oscillation of B (pi / 2)
  k: 0.84                 # wave number of the meander
  c: 0.12                 # eastward phase speed of the meander

vehicle:
  speed: 0.5              # speed through water: half the jet's peak current

uncertainty:              # 5 % relative error on u, v and the vehicle speed
  current: 0.05
  speed: 0.05
  current_mode: relative
  speed_mode: relative

domain:
  x: [0, 10]
  y: [-4, 4]

graph:
  spacing: 0.1            # 101 x 81 vertices
  connectivity: 16

search:
  algorithm: RZA*TVE
  dphi_max_deg: 30
  zermelo_steps: 2

robust:
  start_time_spacing_fraction: 0.25
  max_extra_start_times: 8

mission:
  start: [1, -3]          # SP1
  goal: [9, 3]
  departure_time: 0
