daemon:
  forecast_dir: fc
  output_dir: out/not/yet
  telemetry: { socket: { port: 7000, bind: 10.0.0.5, allow_remote: true } }
