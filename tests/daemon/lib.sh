# Helpers for the daemon integration tests: bash and coreutils only (no python, no jq).
# Sourced by tests/daemon/*.sh, which are called as: <script> <meander> <work folder> <source tree>.

set -u
BIN=$1
WORK=$2
SRC=$3
DAEMON_PID=
rm -rf "$WORK"
mkdir -p "$WORK"

fail() {
  echo "FAIL: $*" >&2
  if [ -f "$WORK/daemon.log" ]; then
    echo "--- daemon log (last 40 lines) ---" >&2
    tail -n 40 "$WORK/daemon.log" >&2
  fi
  if [ -f "$WORK/out/status.json" ]; then
    echo "--- status.json ---" >&2
    cat "$WORK/out/status.json" >&2
  fi
  if [ -n "$DAEMON_PID" ]; then kill -KILL "$DAEMON_PID" 2>/dev/null; fi
  exit 1
}
pass() { echo "ok: $*"; }

# The first value of "key": in a pretty-printed JSON file (status.json keys are unique enough;
# the first occurrence of a plan key is last_plan's). Numbers and strings without quotes.
json_value() {
  local key=$1 file=$2
  [ -f "$file" ] || return 1
  grep -m1 -o "\"$key\": [^,]*" "$file" | head -n1 | sed -e "s/^\"$key\": //" -e 's/^"//' -e 's/"$//'
}

# wait_until SECONDS COMMAND...: polls COMMAND every 0.1 s until it succeeds or time runs out.
wait_until() {
  local deadline=$(( $(date +%s%N) + ${1%.*} * 1000000000 ))
  shift
  while ! "$@" >/dev/null 2>&1; do
    [ "$(date +%s%N)" -lt "$deadline" ] || return 1
    sleep 0.1
  done
}

# Numeric comparisons usable with wait_until.
value_at_least() { local v; v=$(json_value "$1" "$3") || return 1; [ -n "$v" ] && [ "$v" != null ] && [ "$v" -ge "$2" ]; }
value_is() { local v; v=$(json_value "$1" "$3") || return 1; [ "$v" = "$2" ]; }
log_has() { grep -q -- "$1" "$WORK/daemon.log"; }

# settled: waits until the daemon has rewritten status.json since the call and says it is not
# busy. The heartbeat proves its loop ran after everything sent so far and that it is alive;
# "busy": false that no forecast load or search is pending. A condition, never a fixed sleep.
status_newer_and_idle() { [ "$(json_value updated_unix_s "$STATUS")" != "$1" ] && value_is busy false "$STATUS"; }
settled() {
  local t0
  t0=$(json_value updated_unix_s "$STATUS")
  wait_until 10 status_newer_and_idle "$t0"
}

# no_temp_files: the output folder holds no temporary or hidden file but the lock. A writer's
# temporary file lives for microseconds (write, fsync, rename); one left behind stays, so
# `wait_until 5 no_temp_files` fails only for a real leftover.
no_temp_files() { ! ls -A "$WORK/out" | grep -v '^\.daemon\.lock$' | grep -q -e '\.tmp' -e '^\.'; }

start_daemon() {
  "$BIN" daemon --config "$1" >>"$WORK/daemon.stdout" 2>>"$WORK/daemon.log" &
  DAEMON_PID=$!
}

alive() { kill -0 "$DAEMON_PID" 2>/dev/null; }

# stop_daemon SIGNAL: sends it and checks the daemon exits 0 within 2 s.
stop_daemon() {
  local t0 t1 rc
  t0=$(date +%s%N)
  kill "-$1" "$DAEMON_PID"
  local deadline=$(( t0 + 2000000000 ))
  while alive; do
    if [ "$(date +%s%N)" -ge "$deadline" ]; then
      fail "the daemon did not exit within 2 s of SIG$1"
    fi
    sleep 0.02
  done
  t1=$(date +%s%N)
  wait "$DAEMON_PID"
  rc=$?
  DAEMON_PID=
  [ "$rc" -eq 0 ] || fail "the daemon exited with $rc after SIG$1 (expected 0)"
  pass "SIG$1: exit 0 after $(( (t1 - t0) / 1000000 )) ms"
}

# drop SOURCE NAME: copies SOURCE into the forecast folder under a temporary name, then renames
# it to NAME (what a forecast downloader does).
drop() {
  cp "$1" "$WORK/fc/.$2.part"
  mv "$WORK/fc/.$2.part" "$WORK/fc/$2"
}

# send LINE: one telemetry line through the FIFO (opened, written, closed, as a logger would).
send() {
  timeout 5 bash -c 'printf "%s\n" "$1" > "$2"' _ "$1" "$WORK/telemetry.fifo" || fail "could not write to the telemetry FIFO"
}
