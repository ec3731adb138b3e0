daemon: { forecast_dir: fc, output_dir: out, heartbeat: 5, poll_ms: often, telemetry: { fifo: t.fifo } }
