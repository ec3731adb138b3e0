# A small study for the tests (tests/cli/evaluate_cli.sh): two jet missions on a coarse grid,
# two error levels, one truth, every strategy.
name: tiny jet study
mission:
  file: ../../../config/examples/jet_sp1.yaml
  override:
    runtime: { threads: 1 }
    graph: { spacing: 0.25 }
missions:
  - { name: SP1, start: [1, -3], goal: [9, 3] }
  - { name: SP5, start: [8, -1], goal: [9, 3] }
truth:
  rms: [0, 0.1]
  length_scale: 1.5
  time_scale: 3
  seed: 5
simulation:
  step: 0.05
  end_time: 30
  surface_period: 2
  arrival_tolerance: 0.1
metrics:
  position_after: 4
