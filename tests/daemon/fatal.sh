#!/usr/bin/env bash
# meander daemon: a fatal error at start is one line in the log and on stderr, the documented
# exit code (2 bad configuration, 1 an input or output), and status.json saying "failed" and
# why -- keeping what a restart resumes from, and never touching the status.json of another
# daemon that is running on the folder. A clean SIGTERM leaves "stopped" with exit code 0.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/fc"
CONFIG=$WORK/mission.yaml
STATUS=$WORK/out/status.json
LOG=$WORK/daemon.log  # the daemon's own log file (daemon.log), stderr goes elsewhere
write_config() {  # write_config [VEHICLE KEY] [FORECAST DIR] [TELEMETRY]
  cat >"$CONFIG" <<YAML
field:       { kind: meandering_jet }
vehicle:     { ${1:-speed}: 0.5 }
domain:      { x: [0, 10], y: [-4, 4] }
graph:       { spacing: 0.1, connectivity: 16 }
mission:     { start: [1, -3], goal: [9, 3], departure_time: 0 }
daemon:
  forecast_dir: ${2:-fc}
  output_dir: out
  telemetry: ${3:-{ fifo: telemetry.fifo \}}
  heartbeat_s: 0.3
  poll_ms: 20
  log: daemon.log
YAML
}
# run_fatal CODE: runs the daemon expecting it to exit with CODE at start; stderr in $ERR.
ERR=$WORK/stderr.txt
run_fatal() {
  local rc
  timeout 20 "$BIN" daemon --config "$CONFIG" >"$WORK/stdout.txt" 2>"$ERR"
  rc=$?
  [ "$rc" -eq "$1" ] || { cat "$ERR"; fail "exit $rc, expected $1"; }
}
# one_line REGEX FILE: exactly one line of FILE matches.
one_line() { [ "$(grep -c -E -- "$1" "$2")" -eq 1 ] || { cat "$2" >&2; fail "$2: not exactly one line matching '$1'"; }; }

# --- a run that leaves something to resume from, then kill -9 (status.json says idle) --------
write_config
"$BIN" daemon --config "$CONFIG" 2>>"$WORK/stderr.run" &
DAEMON_PID=$!
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "the daemon did not start"
printf 'field: { kind: meandering_jet, B0: 1.1 }\n' >"$WORK/fc/.a.part" && mv "$WORK/fc/.a.part" "$WORK/fc/a.field.yaml"
send '{"time": 1.0, "x": 1.5, "y": -2.5, "battery_wh": 400}'
wait_until 10 bash -c "grep -A3 '\"position\"' '$STATUS' | grep -q '\"x\": 1.5'" || fail "the fix did not reach status.json"
wait_until 10 value_at_least plans_written 1 "$STATUS" || fail "no plan"
settled || fail "not idle"
kill -KILL "$DAEMON_PID"
wait "$DAEMON_PID" 2>/dev/null
dead=$DAEMON_PID
DAEMON_PID=
[ "$(json_value state "$STATUS")" = idle ] || fail "status.json after kill -9 should still say idle (it says $(json_value state "$STATUS"))"
pass "kill -9 leaves status.json saying idle for the dead pid $dead"

# --- a bad mission key: exit 2, a line in the log and on stderr, status.json failed --------
write_config sped
run_fatal 2
one_line 'mission.yaml: vehicle.sped' "$ERR"
grep -q 'vehicle.sped.*exiting with 2 (bad configuration)' "$ERR" || fail "stderr does not give the exit code's meaning"
one_line 'ERROR start_failed: .*mission.yaml: vehicle.sped' "$LOG"
value_is state failed "$STATUS" || fail "status.json does not say failed"
value_is code 2 "$STATUS" || fail "status.json exit.code is not 2"
grep -A3 '"exit"' "$STATUS" | grep -q '"reason": ".*vehicle.sped' || fail "status.json exit.reason does not name the key"
grep -A2 '"last_error"' "$STATUS" | grep -q 'vehicle.sped' || fail "status.json last_error does not name the key"
[ "$(json_value pid "$STATUS")" != "$dead" ] || fail "status.json still names the dead pid"
[ "$(json_value label "$STATUS")" = a.field.yaml ] || fail "the failed start lost last_forecast"
grep -A3 '"position"' "$STATUS" | grep -q '"x": 1.5' || fail "the failed start lost the last position"
value_is busy false "$STATUS" || fail "a failed daemon should not say busy"
pass "bad mission key: exit 2, one log line, status.json failed naming vehicle.sped, resume data kept"

# --- a missing forecast folder: exit 2 with the key ---------------------------------------
write_config speed nowhere
run_fatal 2
one_line "daemon.forecast_dir: .*nowhere.* does not exist" "$ERR"
one_line 'ERROR start_failed: .*daemon.forecast_dir: .*nowhere' "$LOG"
grep -A3 '"exit"' "$STATUS" | grep -q '"reason": ".*daemon.forecast_dir' || fail "status.json does not say the forecast folder is missing"
pass "missing forecast folder: exit 2, named in the log and status.json"

# --- the next good start resumes from what the failed ones kept ----------------------------
write_config
"$BIN" daemon --config "$CONFIG" 2>>"$WORK/stderr.run" &
DAEMON_PID=$!
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "the good start wrote no status.json"
wait_until 10 log_has "forecast_submitted: a.field.yaml (resumed from status.json)" || fail "the good start did not resume the forecast"
wait_until 10 value_at_least plans_written 1 "$STATUS" || fail "no plan after the good start"
grep -q '"departure_time": 1' "$WORK/out/route.json" || fail "the resumed plan does not leave at the last fix (t=1)"
value_is exit null "$STATUS" || fail "a running daemon's status.json has an exit block"
pass "a good start after the failed ones resumes forecast and fix"

# --- while it runs: a second daemon, good or bad, leaves its status.json alone ---------------
settled || fail "not idle"
cp "$STATUS" "$WORK/status.before"
"$BIN" daemon --config "$CONFIG" >"$WORK/stdout.txt" 2>"$ERR"
rc=$?
[ "$rc" -eq 1 ] || fail "a second daemon on the folder: exit $rc, expected 1"
one_line "another meander daemon \(pid $DAEMON_PID\) is using this output folder" "$ERR"
one_line "start_failed: .*another meander daemon \(pid $DAEMON_PID\)" "$LOG"
write_config sped
run_fatal 2
grep -q "status.json left as it is: .*another meander daemon (pid $DAEMON_PID)" "$ERR" ||
  { cat "$ERR"; fail "a bad config beside a running daemon does not say status.json was left alone"; }
alive || fail "the running daemon died"
[ "$(json_value pid "$STATUS")" = "$DAEMON_PID" ] && [ "$(json_value state "$STATUS")" != failed ] ||
  fail "a second daemon's failure overwrote the running daemon's status.json"
pass "a second daemon (good config: exit 1; bad: exit 2) does not touch the running one's status.json"

# --- SIGTERM: stopped, exit code 0, the reason ---------------------------------------------
write_config
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID"
rc=$?
DAEMON_PID=
[ "$rc" -eq 0 ] || fail "SIGTERM: exit $rc"
value_is state stopped "$STATUS" || fail "status.json does not say stopped after SIGTERM"
value_is code 0 "$STATUS" || fail "status.json exit.code is not 0 after SIGTERM"
grep -A3 '"exit"' "$STATUS" | grep -q '"reason": "SIGTERM: clean stop"' || fail "status.json does not give SIGTERM as the reason"
pass "SIGTERM: status.json stopped, exit code 0, reason SIGTERM"

# --- an input that cannot be opened: exit 1 (the telemetry port in use) --------------------
# A daemon on another output folder holds a port; this one asks for the same port.
mkdir -p "$WORK/other"
sed -e 's|output_dir: out|output_dir: other/out|' -e 's|log: daemon.log|log: other/daemon.log|' \
    -e 's|telemetry: .*|telemetry: { socket: { port: 0 } }|' "$CONFIG" >"$WORK/other.yaml"
"$BIN" daemon --config "$WORK/other.yaml" 2>>"$WORK/stderr.run" &
DAEMON_PID=$!
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$WORK/other/out/status.json'" || fail "the daemon on the socket did not start"
port=$(json_value telemetry "$WORK/other/out/status.json" | sed -n 's/^tcp 127\.0\.0\.1:\([0-9]*\)$/\1/p')
[ -n "$port" ] || fail "no port"
write_config speed fc "{ socket: { port: $port } }"
run_fatal 1
one_line "127.0.0.1:$port.*exiting with 1" "$ERR"
one_line "ERROR start_failed: .*127.0.0.1:$port" "$LOG"
value_is state failed "$STATUS" && value_is code 1 "$STATUS" || fail "status.json does not say failed with exit code 1"
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID"
DAEMON_PID=
pass "telemetry port $port in use: exit 1, in the log and status.json"

# --- a daemon section that cannot be read: stderr only, nothing written ---------------------
cp "$STATUS" "$WORK/status.before"
write_config
sed -i 's|^  heartbeat_s: 0.3|  heartbeat: 3|' "$CONFIG"
run_fatal 2
one_line 'mission.yaml: daemon.heartbeat: unknown key' "$ERR"
cmp -s "$STATUS" "$WORK/status.before" || fail "status.json changed although the daemon section names no folder it can trust"
pass "unreadable daemon section: exit 2 on stderr, status.json untouched"
echo "all fatal-start checks passed"
