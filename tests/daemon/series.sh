#!/usr/bin/env bash
# meander daemon joining forecast files into one series (docs/daemon.md "Forecast series"): the
# NJ shelf example forecast cut in two by python3-netcdf4 (as a service delivers a run in
# pieces); the first piece alone is too short for the crossing, the second joins it and the plan
# is found; a corrupt third file is rejected with its series, tried alone and rejected, the plan
# kept; a restart resumes the whole series; series_max_files: 1 takes each file alone.
source "$(dirname "$0")/lib.sh"
NC=$SRC/config/examples/forecasts/nj_shelf_hycom.nc
PY=${PYTHON3:-/usr/bin/python3}
[ -f "$NC" ] || fail "$NC is missing (the build target example_forecasts writes it)"
"$PY" -c 'import netCDF4' 2>/dev/null || { echo "SKIP: $PY has no netCDF4"; exit 77; }
"$PY" "$SRC/tests/data/split_forecast_times.py" "$NC" "$WORK/first.nc" 0 40 || fail "could not write first.nc"
"$PY" "$SRC/tests/data/split_forecast_times.py" "$NC" "$WORK/second.nc" 30 121 || fail "could not write second.nc"
mkdir -p "$WORK/fc"
CONFIG=$WORK/nj.yaml
write_config() {  # write_config [SERIES_MAX_FILES]
  sed -e "s|files: \[forecasts/nj_shelf_hycom.nc\]|files: [$NC]|" "$SRC/config/examples/nj_shelf_hycom.yaml" >"$CONFIG"
  cat >>"$CONFIG" <<YAML
daemon:
  forecast_dir: fc
  output_dir: out
  forecast_patterns: "*.nc"
  telemetry: { fifo: telemetry.fifo }
  heartbeat_s: 1
  poll_ms: 20
  series_max_files: ${1:-8}
  log: daemon.log
YAML
}
write_config
STATUS=$WORK/out/status.json
ROUTE=$WORK/out/route.json

start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json saying waiting_for_forecast"

# The first piece alone ends after 40 h: the 66-75 h crossing has no route on it.
drop "$WORK/first.nc" run_a.nc
wait_until 30 bash -c "grep -A3 '\"last_plan\"' '$STATUS' | grep -q '\"status\": \"no_route\"'" ||
  fail "the first piece alone did not give a no_route plan"
[ ! -e "$ROUTE" ] || fail "a route.json from a forecast too short for the crossing"
pass "first piece alone: no route (the forecast ends too soon)"

# The second piece joins the first: one forecast, a plan.
drop "$WORK/second.nc" run_b.nc
wait_until 30 value_at_least plans_written 1 "$STATUS" || fail "no plan once the second piece joined the first"
log_has 'forecast_submitted: run_b.nc (new in the forecast folder, joined with run_a.nc)' ||
  fail "the log does not say run_b.nc was joined with run_a.nc"
grep -A12 '"last_forecast"' "$STATUS" | grep -A3 '"files"' | grep -q 'run_a.nc' &&
  grep -A12 '"last_forecast"' "$STATUS" | grep -A3 '"files"' | grep -q 'run_b.nc' ||
  fail "status.json's last_forecast does not list both files of the series"
grep -q '"status": "found"' "$ROUTE" || fail "route.json is not a found route"
pass "second piece joined: one forecast of 2 files, route found"

# A corrupt file: rejected with its series, tried alone, rejected; the plan stays.
cp "$ROUTE" "$WORK/route.before"
head -c 4096 "$NC" >"$WORK/cut.nc"
drop "$WORK/cut.nc" run_c.nc
wait_until 30 log_has 'forecast_submitted: run_c.nc (alone, after the series was rejected)' ||
  fail "the corrupt file was not tried alone after its series was rejected"
wait_until 30 bash -c "[ \$(grep -c 'forecast_rejected: run_c.nc' '$WORK/daemon.log') -ge 2 ]" ||
  fail "the corrupt file alone was not rejected"
settled || fail "no idle heartbeat after the corrupt file"
alive || fail "the daemon died on a corrupt file in a series"
cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed after a rejected file"
grep -A12 '"last_forecast"' "$STATUS" | grep -A3 '"files"' | grep -q 'run_c.nc' &&
  fail "the rejected file entered the series"
pass "corrupt third file: rejected with the series and alone; the 2-file forecast and its plan kept"

# A restart resumes the series as one forecast.
stop_daemon TERM
start_daemon "$CONFIG"
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "the restarted daemon wrote no status.json"
wait_until 30 log_has 'forecast_submitted: run_b.nc (resumed from status.json, joined with run_a.nc)' ||
  fail "the restart did not resume the series"
wait_until 30 bash -c "grep -A12 '\"last_forecast\"' '$STATUS' | grep -q '\"version\": 1'" || fail "the resumed series did not load"
wait_until 30 bash -c "grep -A4 '\"last_plan\"' '$STATUS' | grep -q '\"status\": \"found\"'" || fail "no plan on the resumed series"
pass "restart: the 2-file series resumed and planned"
stop_daemon TERM

# series_max_files: 1 takes each file alone: the second piece by itself starts 30 h in.
rm -rf "$WORK/out" "$WORK/fc"/*
: >"$WORK/daemon.log"
write_config 1
start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json (series_max_files 1)"
drop "$WORK/first.nc" run_a.nc
wait_until 30 bash -c "grep -A3 '\"last_plan\"' '$STATUS' | grep -q '\"status\"'" || fail "no plan event on run_a.nc"
drop "$WORK/second.nc" run_b.nc
wait_until 30 log_has 'forecast_submitted: run_b.nc (new in the forecast folder)' || fail "run_b.nc was not submitted alone"
log_has 'joined with' && fail "series_max_files: 1 still joined files"
pass "series_max_files: 1: each file alone"
stop_daemon TERM
echo "all series daemon checks passed"
