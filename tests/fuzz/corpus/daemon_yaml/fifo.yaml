field:       { kind: meandering_jet }
vehicle:     { speed: 0.5 }
domain:      { x: [0, 10], y: [-4, 4] }
mission:     { start: [1, -3], goal: [9, 3], departure_time: 0 }
daemon:
  forecast_dir: fc
  output_dir: out
  telemetry: { fifo: telemetry.fifo }
  heartbeat_s: 0.5
  poll_ms: 20
