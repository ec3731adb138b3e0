# The paper's jet benchmark under forecast error: the five benchmark starts to the goal (9, 3),
# each flown by every strategy through truths that differ from the forecast by a random error
# field of 0, 5, 10 and 20 % of the jet's peak speed (RMS per component), two truths per level.
# The robust plans use the mission's own 5 % bounds (config/examples/jet_sp1.yaml).
#
#   meander evaluate config/studies/jet_error.yaml --out out/jet_error
#
# Every key: docs/evaluation.md.
name: jet benchmark under forecast error
mission:
  file: ../examples/jet_sp1.yaml
  override:
    runtime: { threads: 1 }        # one scheduler thread per run: the study runs runs in parallel
    # Refined legs of at least 8 grid spacings (0.8), not the default 2: the simulated glider
    # switches to the next waypoint within arrival_tolerance (0.05), so it cuts every corner,
    # and on 0.2-long legs that turns its line by up to ~14 degrees; where SP5 crosses the jet
    # (cross current within ~10 % of the glider's speed) that turn carries it off the crossing.
    # Legs many times longer than the tolerance keep the cut small. docs/evaluation.md, "The
    # jet benchmark", has the measured comparison.
    search: { refine_leg_spacings: 8 }
missions:
  - { name: SP1, start: [1, -3],   goal: [9, 3] }
  - { name: SP2, start: [1, 1],    goal: [9, 3] }
  - { name: SP3, start: [4, -2],   goal: [9, 3] }
  - { name: SP4, start: [5.5, 3],  goal: [9, 3] }
  - { name: SP5, start: [8, -1],   goal: [9, 3] }
truth:
  kind: error_field
  rms: [0, 0.05, 0.1, 0.2]         # fractions of the forecast's max speed
  length_scale: 1.5                # a fifth of the meander's wavelength (2 pi / k = 7.5)
  time_scale: 3                    # the meander's period is 2 pi / omega = 15.7
  realisations: 2
  seed: 1
strategies: [robust_replan, nominal_replan, robust_static, nominal_static, straight, hindsight]
simulation:
  step: 0.02
  end_time: 30
  surface_period: 2
  arrival_tolerance: 0.05
metrics:
  position_after: 4                # where the glider is 4 time units after departure
