#!/usr/bin/env bash
# meander daemon with u and v delivered in separate files (docs/daemon.md "Series", issue 11):
# the NJ shelf example forecast cut in two runs (tests/data/split_forecast_times.py) and each
# run split into a u-file and a v-file (tests/data/split_forecast_uv.py), all by
# python3-netcdf4. A u-file alone waits (not rejected); its v-file makes one forecast with it;
# the second run's pair joins the first's in time and the plan is found; a restart resumes the
# four files; series_max_files: 1 still pairs a u-file with its v-file (a pair counts as one);
# on a first start with both files of a pair in the folder, the pair loads.
source "$(dirname "$0")/lib.sh"
NC=$SRC/config/examples/forecasts/nj_shelf_hycom.nc
PY=${PYTHON3:-/usr/bin/python3}
[ -f "$NC" ] || fail "$NC is missing (the build target example_forecasts writes it)"
"$PY" -c 'import netCDF4' 2>/dev/null || { echo "SKIP: $PY has no netCDF4"; exit 77; }
"$PY" "$SRC/tests/data/split_forecast_times.py" "$NC" "$WORK/a.nc" 0 40 || fail "could not write a.nc"
"$PY" "$SRC/tests/data/split_forecast_times.py" "$NC" "$WORK/b.nc" 30 121 || fail "could not write b.nc"
for r in a b; do
  "$PY" "$SRC/tests/data/split_forecast_uv.py" "$WORK/$r.nc" "$WORK/${r}_u.nc" "$WORK/${r}_v.nc" >/dev/null ||
    fail "could not split $r.nc"
done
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
files_listed() {  # files_listed NAME...: status.json's last_forecast.files lists every NAME
  local f
  for f in "$@"; do grep -A12 '"last_forecast"' "$STATUS" | grep -A6 '"files"' | grep -q "$f" || return 1; done
}

start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json saying waiting_for_forecast"

# A u-file alone waits for its v-file: not a rejected forecast.
drop "$WORK/a_u.nc" run_a_u.nc
wait_until 10 log_has 'forecast_waiting: run_a_u.nc: holds one velocity component only' ||
  fail "the u-file alone was not kept waiting for its partner"
settled || fail "no idle heartbeat after the u-file"
log_has 'forecast_rejected' && fail "the u-file alone was rejected"
value_is state waiting_for_forecast "$STATUS" || fail "a forecast was loaded from a u-file alone"
pass "u-file alone: waiting for its v-file, not rejected"

# Its v-file: one forecast of the two files (40 h: too short for the crossing, no route).
drop "$WORK/a_v.nc" run_a_v.nc
wait_until 30 log_has 'forecast_submitted: run_a_v.nc (new in the forecast folder, joined with run_a_u.nc)' ||
  fail "the v-file was not read with its u-file"
wait_until 30 bash -c "grep -A3 '\"last_plan\"' '$STATUS' | grep -q '\"status\": \"no_route\"'" ||
  fail "no plan (no_route) on the first pair"
files_listed run_a_u.nc run_a_v.nc || fail "status.json's last_forecast does not list the pair"
pass "v-file arrived: read with its u-file as one forecast"

# The second run, v-file first: it waits, the plan stays; its u-file joins the pair to the series.
drop "$WORK/b_v.nc" run_b_v.nc
wait_until 10 log_has 'forecast_waiting: run_b_v.nc' || fail "the second run's v-file did not wait"
settled || fail "no idle heartbeat after the second v-file"
drop "$WORK/b_u.nc" run_b_u.nc
wait_until 30 log_has 'forecast_submitted: run_b_u.nc (new in the forecast folder, joined with run_a_u.nc, run_a_v.nc, run_b_v.nc)' ||
  fail "the second pair was not joined with the first"
wait_until 30 value_at_least plans_written 1 "$STATUS" || fail "no plan on the two pairs joined in time"
grep -q '"status": "found"' "$ROUTE" || fail "route.json is not a found route"
files_listed run_a_u.nc run_a_v.nc run_b_u.nc run_b_v.nc || fail "status.json's last_forecast does not list the 4 files"
log_has 'forecast_rejected' && fail "a forecast was rejected on the way"
pass "second run's pair joined the first: route found"

# A restart resumes the four files as one forecast.
stop_daemon TERM
start_daemon "$CONFIG"
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "the restarted daemon wrote no status.json"
wait_until 30 log_has 'forecast_submitted: run_b_u.nc (resumed from status.json, joined with run_a_u.nc, run_a_v.nc, run_b_v.nc)' ||
  fail "the restart did not resume the 4 files"
wait_until 30 bash -c "grep -A4 '\"last_plan\"' '$STATUS' | grep -q '\"status\": \"found\"'" || fail "no plan on the resumed series"
pass "restart: the two pairs resumed and planned"
stop_daemon TERM

# series_max_files: 1: a pair is one forecast file's worth: the second pair alone.
rm -rf "$WORK/out" "$WORK/fc"/*
: >"$WORK/daemon.log"
write_config 1
start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json (series_max_files 1)"
drop "$WORK/a_u.nc" run_a_u.nc
drop "$WORK/a_v.nc" run_a_v.nc
wait_until 30 bash -c "grep -A3 '\"last_plan\"' '$STATUS' | grep -q '\"status\"'" || fail "no plan event on the first pair"
drop "$WORK/b_u.nc" run_b_u.nc
wait_until 10 log_has 'forecast_waiting: run_b_u.nc' || fail "the u-file did not wait (series_max_files 1)"
drop "$WORK/b_v.nc" run_b_v.nc
wait_until 30 log_has 'forecast_submitted: run_b_v.nc (new in the forecast folder, joined with run_b_u.nc)' ||
  fail "the second pair was not read alone as a pair (series_max_files 1)"
log_has 'forecast_submitted: run_b_v.nc (.*run_a' && fail "series_max_files: 1 still joined the first pair"
pass "series_max_files: 1: each pair alone, still a pair"
stop_daemon TERM

# A first start with a pair already in the folder: the newest file waits, its partner loads it.
rm -rf "$WORK/out" "$WORK/fc"/*
: >"$WORK/daemon.log"
write_config
cp "$WORK/a_v.nc" "$WORK/fc/run_a_v.nc"
touch -d '-1 minute' "$WORK/fc/run_a_v.nc"
cp "$WORK/a_u.nc" "$WORK/fc/run_a_u.nc"
start_daemon "$CONFIG"
wait_until 30 log_has 'forecast_submitted: run_a_v.nc (.*joined with run_a_u.nc)' ||
  fail "the pair in the folder at start was not read together"
wait_until 30 bash -c "grep -A12 '\"last_forecast\"' '$STATUS' | grep -q '\"version\": 1'" || fail "the pair at start did not load"
pass "first start: the pair in the folder loaded"
stop_daemon TERM
echo "all split daemon checks passed"
