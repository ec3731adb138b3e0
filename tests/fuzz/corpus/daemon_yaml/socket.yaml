daemon:
  forecast_dir: fc
  output_dir: out
  forecast_patterns: "*.nc"
  forecast_watch: poll
  telemetry: { socket: { port: 0, bind: 127.0.0.1, max_clients: 4 } }
  heartbeat_s: 1
  poll_ms: 20
  log: daemon.log
