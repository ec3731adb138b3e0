#!/usr/bin/env bash
# meander daemon --check-config: 0 for a good file, 2 with the file and key named for a bad one.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/fc"
mission='field: { kind: uniform, u: 0.1, v: 0 }
vehicle: { speed: 1 }
domain: { x: [0, 10], y: [0, 10] }
graph: { spacing: 1 }
mission: { start: [1, 1], goal: [9, 9] }'

# expect CODE REGEX FILE: runs --check-config and checks the exit code and the output.
expect() {
  local code=$1 regex=$2 file=$3 rc
  "$BIN" daemon --config "$file" --check-config >"$WORK/out.txt" 2>&1
  rc=$?
  [ "$rc" -eq "$code" ] || { cat "$WORK/out.txt"; fail "$file: exit $rc, expected $code"; }
  grep -q -E -- "$regex" "$WORK/out.txt" || { cat "$WORK/out.txt"; fail "$file: output does not match '$regex'"; }
  pass "$(basename "$file"): exit $code, $(head -n1 "$WORK/out.txt")"
}
case_file() { printf '%s\n%s\n' "$mission" "$2" >"$WORK/$1.yaml"; echo "$WORK/$1.yaml"; }

expect 0 'configuration OK' "$(case_file good 'daemon:
  forecast_dir: fc
  output_dir: out/not/yet
  telemetry: { socket: { port: 0 } }')"
[ ! -e "$WORK/out" ] || fail "--check-config created the output folder"
expect 2 'unknown_key.yaml: daemon.heartbeat: unknown key' "$(case_file unknown_key 'daemon:
  forecast_dir: fc
  output_dir: out
  heartbeat: 5
  telemetry: { fifo: t.fifo }')"
expect 2 'wrong_type.yaml: daemon.poll_ms: must be a number' "$(case_file wrong_type 'daemon:
  forecast_dir: fc
  output_dir: out
  poll_ms: often
  telemetry: { fifo: t.fifo }')"
expect 2 'remote.yaml: daemon.telemetry.socket.bind: .* not a loopback address' "$(case_file remote 'daemon:
  forecast_dir: fc
  output_dir: out
  telemetry: { socket: { port: 7000, bind: 10.0.0.5 } }')"
expect 2 'no_dir.yaml: daemon.forecast_dir: .*does not exist' "$(case_file no_dir 'daemon:
  forecast_dir: nowhere
  output_dir: out
  telemetry: { fifo: t.fifo }')"
expect 2 'no_daemon.yaml: daemon: required section is missing' "$(case_file no_daemon '')"
expect 2 'bad_mission.yaml: vehicle.sped' "$(printf '%s\n' "${mission/speed/sped}" 'daemon: { forecast_dir: fc, output_dir: out, telemetry: { fifo: t.fifo } }' >"$WORK/bad_mission.yaml"; echo "$WORK/bad_mission.yaml")"
"$BIN" daemon --check-config --config "$WORK/missing.yaml" >"$WORK/out.txt" 2>&1
[ $? -eq 2 ] && grep -q 'missing.yaml: cannot read' "$WORK/out.txt" || fail "a missing config file is not exit 2 naming it"
pass "missing file: exit 2"
echo "all check-config cases passed"
