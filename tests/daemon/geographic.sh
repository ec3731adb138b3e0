#!/usr/bin/env bash
# meander daemon on the geographic example mission (New Jersey shelf, HYCOM-layout netCDF written
# by the build), telemetry over the loopback TCP socket: a plan with every operator file, a
# replan on a lon/lat/UTC fix, a corrupt netCDF file rejected with the plan kept, SIGTERM.
source "$(dirname "$0")/lib.sh"
NC=$SRC/config/examples/forecasts/nj_shelf_hycom.nc
[ -f "$NC" ] || fail "$NC is missing (the build target example_forecasts writes it)"
mkdir -p "$WORK/fc"
CONFIG=$WORK/nj.yaml
sed -e "s|files: \[forecasts/nj_shelf_hycom.nc\]|files: [$NC]|" "$SRC/config/examples/nj_shelf_hycom.yaml" >"$CONFIG"
grep -q "files: \[$NC\]" "$CONFIG" || fail "could not point the example mission at $NC"
cat >>"$CONFIG" <<YAML
daemon:
  forecast_dir: fc
  output_dir: out
  forecast_patterns: "*.nc"
  telemetry: { socket: { port: 0 } }
  heartbeat_s: 1
  poll_ms: 20
  log: daemon.log
YAML
STATUS=$WORK/out/status.json
ROUTE=$WORK/out/route.json
"$BIN" daemon --config "$CONFIG" --check-config >/dev/null || fail "--check-config refuses the geographic config"

start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json saying waiting_for_forecast"
port=$(json_value telemetry "$STATUS" | sed -n 's/^tcp 127\.0\.0\.1:\([0-9]*\)$/\1/p')
[ -n "$port" ] || fail "status.json does not give the telemetry port (telemetry: $(json_value telemetry "$STATUS"))"
pass "listening for telemetry on 127.0.0.1:$port"

drop "$NC" hycom_2024060100.nc
wait_until 20 value_at_least plans_written 1 "$STATUS" || fail "no plan after the forecast"
for f in route.json route.csv plot.svg route.geojson route_waypoints.geojson goto_waypoints.geojson \
         route.gpx route.kml goto_l10.ma moos_points.txt; do
  [ -s "$WORK/out/$f" ] || fail "$f missing after a geographic plan"
done
grep -q 'forecast hycom_2024060100.nc' "$WORK/out/route.gpx" || fail "route.gpx does not name its forecast"
# The example's run (2024-06-01T00Z) is years old by the wall clock: loaded, planned, and flagged.
log_has 'WARN forecast_stale: hycom_2024060100.nc: its run 2024-06-01T00:00:00Z is [0-9.]* h old (more than daemon.stale_forecast_h, 48 h)' ||
  fail "the log does not warn that the forecast is stale"
grep -A14 '"last_forecast"' "$STATUS" | grep -q '"stale": true' || fail "status.json does not flag the stale forecast"
log_has 'plan: plan 1: found on forecast version 1, departing 2024-06-01T06:00:00Z, arriving 2024-06-0[0-9]T[0-9:]*Z \.\. 2024-06-0[0-9]T[0-9:]*Z ([0-9.]* \.\. [0-9.]* h)' ||
  fail "the log does not give the plan's departure and arrival in UTC"
grep -q '"departure_utc": "2024-06-01T06:00:00Z"' "$STATUS" || fail "status.json last_plan departure_utc is not the mission's"
grep -A3 '"arrival"' "$STATUS" | grep -q '"min_utc": "2024-06-0' || fail "status.json has no UTC arrival"
grep -q 'behavior_name=goto_list' "$WORK/out/goto_l10.ma" || fail "goto_l10.ma is not a goto list"
grep -q '"forecast_label": "hycom_2024060100.nc"' "$ROUTE" || fail "route.json does not name its forecast"
grep -q '"has_land": true' "$ROUTE" || fail "route.json's grid is not the forecast's land-masked grid"
grep -A12 '"forecast": {' "$ROUTE" | grep -A2 '"coverage_utc": \[' | grep -q '"2024-0' ||
  fail "route.json's forecast block does not give the times the forecast covers"
grep -A14 '"last_forecast"' "$STATUS" | grep -A2 '"coverage_utc": \[' | grep -q '"2024-0' ||
  fail "status.json's last_forecast does not give the times the forecast covers"
# Who made the forecast and how old its run was, in the log, status.json and route.json.
log_has 'INFO forecast_loaded: hycom_2024060100.nc as version 1, from meander synthetic forecast, run 2024-06-01T00:00:00Z ([0-9.]* h old)' ||
  fail "the log does not name the forecast's provider, run and age"
grep -A20 '"last_forecast"' "$STATUS" | grep -q '"provider": "meander synthetic forecast"' ||
  fail "status.json's last_forecast does not name the provider"
grep -A12 '"last_good_plan"' "$STATUS" | grep -q '"forecast_run_utc": "2024-06-01T00:00:00Z"' &&
  grep -A12 '"last_good_plan"' "$STATUS" | grep -q '"forecast_age_h": [0-9]' ||
  fail "status.json's last_good_plan does not give its forecast's run and age"
grep -A20 '"forecast": {' "$ROUTE" | grep -q '"provider": "meander synthetic forecast"' ||
  fail "route.json's forecast block does not name the provider"
pass "forecast -> plan: route.json, plot.svg, route.geojson, goto_l10.ma, moos_points.txt; arrival $(grep -A3 '"arrival"' "$STATUS" | grep -m1 min_utc | tr -d ' ,')"

# A fix three hours later, offshore of the start, over TCP (bash's /dev/tcp).
cp "$WORK/out/goto_l10.ma" "$WORK/goto.before"
exec 3<>"/dev/tcp/127.0.0.1/$port" || fail "cannot connect to the telemetry socket"
printf '%s\n' '{"time": "2024-06-01T09:00:00Z", "lon": -74.0, "lat": 39.42, "battery_wh": 800}' >&3
printf '%s\n' '{"time": "2024-06-01T09:00:00Z", "lon": -74.0, "lat": 95}' >&3
exec 3>&-
wait_until 20 value_at_least plans_written 2 "$STATUS" || fail "no replan after a TCP fix"
wait_until 5 value_is departure_utc 2024-06-01T09:00:00Z "$STATUS" || fail "the replan does not depart at the fix's UTC time"
grep -q '"departure_utc": "2024-06-01T09:00:00Z"' "$ROUTE" || fail "route.json does not depart at 09:00Z"
cmp -s "$WORK/out/goto_l10.ma" "$WORK/goto.before" && fail "goto_l10.ma not rewritten for the replan"
wait_until 5 value_at_least telemetry_rejected 1 "$STATUS" || fail "the line with lat 95 was not rejected"
log_has 'lat: must be within \[-90, 90\]' || fail "the log does not give the reason for lat 95"
pass "TCP fix (lon/lat, UTC) -> replan departing 09:00Z; bad line rejected"

# A fix outside the mission's box: the plan fails (invalid start), the last good plan stays.
cp "$ROUTE" "$WORK/route.before"
printf '%s\n' '{"time": "2024-06-01T10:00:00Z", "lon": -75.5, "lat": 39.0}' >"/dev/tcp/127.0.0.1/$port" ||
  fail "cannot send over the telemetry socket"
wait_until 20 bash -c "grep -A3 '\"last_plan\"' '$STATUS' | grep '\"status\"' | grep -v -q found" ||
  fail "a fix outside the box did not give a failed plan in status.json"
log_has 'WARN plan: invalid_start' || fail "the failed plan is not in the log"
cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed after a failed plan"
pass "fix outside the box -> $(grep -A3 '"last_plan"' "$STATUS" | grep -m1 '"status"' | tr -d ' ,'), route.json kept"

# A truncated netCDF file: rejected by the reader, the plan and operator files kept.
cp "$ROUTE" "$WORK/route.before"
cp "$WORK/out/route.geojson" "$WORK/geojson.before"
head -c 4096 "$NC" >"$WORK/truncated.nc"
drop "$WORK/truncated.nc" hycom_2024060200.nc
wait_until 20 bash -c "grep -A1 '\"last_rejected_forecast\"' '$STATUS' | grep -q hycom_2024060200.nc" ||
  fail "the truncated forecast was not reported as rejected"
settled || fail "no idle heartbeat after the truncated forecast"
alive || fail "the daemon died on a truncated forecast"
cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed after a rejected forecast"
cmp -s "$WORK/out/route.geojson" "$WORK/geojson.before" || fail "route.geojson changed after a rejected forecast"
grep -A3 '"last_rejected_forecast"' "$STATUS" | grep '"message"' | grep -q 'hycom_2024060200.nc' ||
  fail "the rejection message does not name the file"
pass "truncated netCDF rejected ($(grep -A3 '"last_rejected_forecast"' "$STATUS" | grep -m1 '"message"' | cut -c1-120)...); plan kept"

stop_daemon TERM

# A first start (no status.json) on a folder whose newest file is the truncated one: the reader
# rejects it and the daemon goes on to the good file before it, instead of waiting for the next.
rm -rf "$WORK/out"
: >"$WORK/daemon.log"
start_daemon "$CONFIG"
wait_until 30 value_at_least plans_written 1 "$STATUS" || fail "no plan at a first start whose newest forecast file is corrupt"
[ "$(json_value label "$STATUS")" = hycom_2024060100.nc ] || fail "the first start did not load the good forecast before the corrupt one"
log_has 'forecast_submitted: hycom_2024060200.nc (newest in the forecast folder at start)' ||
  fail "the first start did not try the newest file first"
log_has 'forecast_start: hycom_2024060200.nc was rejected: trying the next newest forecast file, hycom_2024060100.nc' ||
  fail "the log does not say the start went on to the next newest file"
grep -q '"status": "found"' "$ROUTE" || fail "no route from the good forecast at a first start"
pass "first start: the corrupt newest file rejected, the good one before it loaded and planned"
stop_daemon TERM
echo "all geographic daemon checks passed"
