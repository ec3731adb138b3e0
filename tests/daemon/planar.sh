#!/usr/bin/env bash
# meander daemon on a planar mission with analytic forecast files (*.field.yaml), telemetry
# through a FIFO: a plan per forecast, a replan on telemetry, bad telemetry and corrupt forecasts
# survived with the last good plan kept, a burst of inputs planned on the newest data, SIGTERM
# mid-search, a restart that carries on from status.json, SIGHUP reloads good and bad.
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/fc"
CONFIG=$WORK/mission.yaml
write_config() {  # write_config HEARTBEAT_S [EXTRA DAEMON LINE] [ALGORITHM]
  cat >"$CONFIG" <<YAML
field:       { kind: meandering_jet }
vehicle:     { speed: 0.5 }
uncertainty: { current: 0.05, speed: 0.05 }
domain:      { x: [0, 10], y: [-4, 4] }
graph:       { spacing: 0.05, connectivity: 16 }
search:      { algorithm: ${3:-RZA*TVE} }
mission:     { start: [1, -3], goal: [9, 3], departure_time: 0 }
energy:      { reserve_wh: 10, fallback: [2, -3] }
daemon:
  forecast_dir: fc
  output_dir: out
  telemetry: { fifo: telemetry.fifo }
  heartbeat_s: $1
  poll_ms: 20
${2:-}
YAML
}
write_config 0.5
STATUS=$WORK/out/status.json
ROUTE=$WORK/out/route.json

printf 'field: { kind: meandering_jet, B0: 1.2 }\n' >"$WORK/jet1.yaml"
printf 'field: { kind: meandering_jet, B0: 1.0 }\n' >"$WORK/jet2.yaml"
printf 'field: { kind: meandering_jet, B0: 0.9 }\n' >"$WORK/jet3.yaml"
printf 'field: { kind: meandering_jet, B0: 1.1, epsilon: 0.2 }\n' >"$WORK/jet4.yaml"
printf 'field: { kind: meandering_jet, B0: oops }\n' >"$WORK/bad.yaml"
printf 'CDF\001 this is not a netCDF file\n' >"$WORK/bad.nc"

# --- start: no forecast yet ---------------------------------------------------------------
start_daemon "$CONFIG"
wait_until 10 value_is state waiting_for_forecast "$STATUS" || fail "no status.json saying waiting_for_forecast"
[ -p "$WORK/telemetry.fifo" ] || fail "the daemon did not create the telemetry FIFO"
[ ! -e "$ROUTE" ] || fail "route.json before any forecast"
"$BIN" daemon --config "$CONFIG" >"$WORK/second.out" 2>&1
rc=$?
[ "$rc" -eq 1 ] && grep -q "another meander daemon (pid $DAEMON_PID) is using this output folder" "$WORK/second.out" ||
  { cat "$WORK/second.out"; fail "a second daemon on the same output folder was not refused (exit $rc)"; }
alive || fail "the first daemon died when a second one was refused"
pass "started, waiting for a forecast; a second daemon on the same output folder refused"

# --- a forecast: a plan ---------------------------------------------------------------------
drop "$WORK/jet1.yaml" jet1.field.yaml
wait_until 10 value_at_least plans_written 1 "$STATUS" || fail "no plan written after the first forecast"
[ -f "$ROUTE" ] && [ -f "$WORK/out/route.csv" ] || fail "route.json/route.csv missing"
grep -q '"status": "found"' "$ROUTE" || fail "route.json is not a found route"
[ "$(json_value version "$STATUS")" = 1 ] || fail "status.json last_forecast.version is not 1"
[ "$(json_value label "$STATUS")" = jet1.field.yaml ] || fail "status.json does not name the forecast"
grep -q '"forecast_label": "jet1.field.yaml"' "$ROUTE" || fail "route.json does not name its forecast"
grep -q '"field": "meandering jet (B0=1.2' "$ROUTE" || fail "route.json does not describe the forecast's field"
[ -s "$WORK/out/plot.svg" ] || fail "plot.svg missing"
wait_until 5 no_temp_files || fail "temporary files left in the output folder"
# search.refine is on by default: the plan log line and route.json report the refinement.
log_has "plan 1: found .*; refined: " || fail "the plan log line does not mention the refinement"
grep -q '"refinement": {' "$ROUTE" || fail "route.json has no refinement block"
pass "forecast 1 -> plan 1 (route.json, route.csv, status.json)"

# --- heartbeat: status.json is rewritten while idle -----------------------------------------
t1=$(json_value updated_unix_s "$STATUS")
wait_until 5 bash -c "[ \"\$(grep -m1 -o '\"updated_unix_s\": [^,]*' '$STATUS')\" != '\"updated_unix_s\": $t1' ]" ||
  fail "status.json heartbeat not rewritten within 5 s (heartbeat_s 0.5)"
json_value plan_age_s "$STATUS" | grep -q '^[0-9]' || fail "plan_age_s missing"
pass "heartbeat"

# --- telemetry: a replan from the new position and time -------------------------------------
send '{"time": 1.5, "x": 2.0, "y": -2.5, "battery_wh": 500}'
wait_until 10 value_at_least plans_written 2 "$STATUS" || fail "no replan after a position fix"
wait_until 5 value_is departure_time 1.5 "$STATUS" || fail "the replan does not depart at the fix time 1.5"
grep -q '"departure_time": 1.5' "$ROUTE" || fail "route.json does not depart at 1.5"
json_value battery_margin_wh "$STATUS" | grep -q '^[0-9-]' || fail "battery_margin_wh missing after a battery reading"
pass "telemetry fix -> replan departing 1.5, battery margin $(json_value battery_margin_wh "$STATUS") Wh"

# --- bad telemetry: logged, skipped, still running ------------------------------------------
send 'this is not json'
send '{"time": 2, "x": 2}'
send '{"time": 2, "x": 1e999, "y": 0}'
send '{"time": 1e999, "x": 1, "y": 0}'
send '{"time": 2, "battery_wh": -1e400}'
wait_until 5 value_at_least telemetry_rejected 5 "$STATUS" || fail "bad telemetry lines not counted"
log_has 'telemetry_rejected: y: missing' || fail "the log does not give the reason for a bad line"
log_has 'telemetry_rejected: a number is out of range' || fail "an overflowing number is not rejected with its reason"
alive || fail "the daemon died on bad telemetry"
pass "bad telemetry lines logged with the reason and skipped"

# --- corrupt forecasts: rejected, the last good plan kept -----------------------------------
cp "$ROUTE" "$WORK/route.before"
plans=$(json_value plans_written "$STATUS")
drop "$WORK/bad.yaml" bad.field.yaml
wait_until 10 log_has 'forecast_rejected: .*bad.field.yaml' || fail "a bad analytic forecast was not rejected in the log"
drop "$WORK/bad.nc" bad.nc
wait_until 10 bash -c "grep -A1 '\"last_rejected_forecast\"' '$STATUS' | grep -q bad.nc" ||
  fail "the corrupt netCDF file was not reported as rejected in status.json"
settled || fail "no idle heartbeat after the corrupt forecasts"
alive || fail "the daemon died on a corrupt forecast"
cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed after corrupt forecasts"
[ "$(json_value plans_written "$STATUS")" = "$plans" ] || fail "a plan was written after corrupt forecasts"
[ "$(json_value version "$STATUS")" = 1 ] || fail "the current forecast is no longer version 1"
pass "corrupt forecasts (YAML and netCDF) rejected; route.json unchanged"

# --- a burst: two forecasts and a fix at once: planned on the newest ------------------------
published0=$(json_value plans_published "$STATUS")
abandoned0=$(json_value searches_abandoned "$STATUS")
drop "$WORK/jet2.yaml" jet2.field.yaml
send '{"time": 2.0, "x": 2.2, "y": -2.4}'
drop "$WORK/jet3.yaml" jet3.field.yaml
wait_until 15 value_is version 3 "$STATUS" || fail "the burst's newest forecast was not loaded as version 3"
wait_until 15 bash -c "grep -A4 '\"last_plan\"' '$STATUS' | grep -q '\"forecast_version\": 3'" ||
  fail "no plan on the newest forecast (version 3) after the burst"
wait_until 15 value_is busy false "$STATUS" || fail "the runtime did not become idle after the burst"
started=$(json_value searches_started "$STATUS")
abandoned=$(json_value searches_abandoned "$STATUS")
published=$(json_value plans_published "$STATUS")
[ "$published" -le "$started" ] || fail "more plans published ($published) than searches started ($started)"
# Three inputs, each preempting the search of the one before: fewer than three plans.
[ $(( published - published0 )) -le 2 ] ||
  fail "the burst of 3 inputs gave $(( published - published0 )) plans: no search was preempted or coalesced"
grep -q '"departure_time": 2' "$ROUTE" || fail "the last plan does not start from the burst's fix (t=2)"
pass "burst of 3 inputs: $(( published - published0 )) plan(s), $(( abandoned - abandoned0 )) search(es) abandoned; the last on forecast 3 from the fix at t=2"

# --- SIGTERM: a clean stop ---------------------------------------------------------------
send '{"time": 2.5, "x": 2.4, "y": -2.3}'
wait_until 5 bash -c "grep -A3 '\"position\"' '$STATUS' | grep -q '\"x\": 2.4'" || fail "the fix at t=2.5 did not reach status.json"
stop_daemon TERM
grep -q '"state": "stopped"' "$STATUS" || fail "status.json does not say stopped"
pass "SIGTERM: clean stop"

# --- restart: carries on from status.json ---------------------------------------------------
# Two forecasts arrive while the daemon is down, a good one then a corrupt one: the restart
# reloads the last one, rejects the corrupt newest and loads the good one before it.
last_label=$(json_value label "$STATUS")
drop "$WORK/jet4.yaml" jet4.field.yaml
sleep 0.05  # distinct mtimes even on a coarse-timestamp file system
drop "$WORK/bad.yaml" jet5.field.yaml
echo 'partial' >"$WORK/out/status.json.tmp.99999"  # what a kill -9 mid-write leaves
start_daemon "$CONFIG"
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "the restarted daemon wrote no status.json"
[ ! -e "$WORK/out/status.json.tmp.99999" ] || fail "a stale temporary file survived the restart"
log_has 'removed a temporary file an interrupted write left' || fail "the stale temporary file's removal is not logged"
wait_until 10 value_is label jet4.field.yaml "$STATUS" || fail "the restart did not load the forecast that arrived while it was down"
wait_until 10 bash -c "grep -A4 '\"last_plan\"' '$STATUS' | grep -q '\"forecast_version\": 2'" || fail "no plan on the newer forecast after the restart"
log_has 'resume: carrying on from' || fail "the restart did not resume from status.json"
log_has "forecast_submitted: $last_label (resumed from status.json)" || fail "the restart did not reload the last forecast $last_label"
log_has 'jet5.field.yaml' || fail "the restart did not try the corrupt newest file jet5"
log_has 'forecast_submitted: jet4.field.yaml (the next newest at start: the newer one was rejected)' ||
  fail "the restart did not go on from the corrupt jet5 to jet4"
grep -A3 '"position"' "$STATUS" | grep -q '"x": 2.4' || fail "the restart lost the last position fix"
grep -q '"departure_time": 2.5' "$ROUTE" || fail "the restarted plan does not depart at the last fix time 2.5"
pass "restart: forecast $last_label reloaded, corrupt jet5 rejected, jet4 picked up, the fix at t=2.5 resumed"

# --- a battery drop below the reserve: the plan goes to the fallback point -----------------
send '{"time": 2.6, "battery_wh": 5}'
wait_until 10 value_is fallback_active true "$STATUS" || fail "a battery reading below the reserve did not trigger the fallback"
wait_until 10 bash -c "grep -A20 '\"last_plan\"' '$STATUS' | grep -A2 '\"goal\"' | grep -q '\"x\": 2.0'" ||
  fail "no plan to the fallback point (2, -3) after the battery drop"
log_has 'fallback_triggered:' || fail "the fallback is not in the log"
json_value battery_margin_wh "$STATUS" | grep -q '^-' || fail "battery_margin_wh is not negative after the drop"
pass "battery 5 Wh (reserve 10) -> fallback, plan to (2, -3), margin $(json_value battery_margin_wh "$STATUS") Wh"

# --- a second restart keeps the fallback ----------------------------------------------------
wait_until 10 value_is busy false "$STATUS"
stop_daemon TERM
start_daemon "$CONFIG"
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "the restarted daemon wrote no status.json"
wait_until 10 value_at_least plans_written 1 "$STATUS" || fail "no plan after the second restart"
[ "$(json_value fallback_active "$STATUS")" = true ] || fail "the restart dropped the battery fallback"
grep -A20 '"last_plan"' "$STATUS" | grep -A2 '"goal"' | grep -q '"x": 2.0' || fail "the restarted plan does not go to the fallback point"
log_has 'resume: the battery fallback was active' || fail "the restart does not say it kept the fallback"
pass "restart: the fallback decision is kept"

# --- SIGHUP: a bad config is refused, a good one applied ------------------------------------
write_config 0.7 "  heartbeat: 3"
kill -HUP "$DAEMON_PID"
wait_until 10 log_has 'reload_failed: .*daemon.heartbeat: unknown key' || fail "SIGHUP with a bad config: no error naming the key"
settled || fail "no idle heartbeat after the bad reload"
alive || fail "the daemon died on a bad config reload"
[ "$(json_value reload_requests "$STATUS")" = 1 ] && [ "$(json_value reloads "$STATUS")" = "" ] ||
  fail "a bad config was applied"
pass "SIGHUP with a bad config: refused naming daemon.heartbeat, still running"

# The good config switches to RTVE, which searches the whole grid: a long search to stop.
write_config 0.7 "" RTVE
kill -HUP "$DAEMON_PID"
wait_until 10 value_at_least reloads 1 "$STATUS" || fail "SIGHUP with a good config: no reload"
log_has 'forecast_submitted: .*(replanning after SIGHUP)' || fail "no replan on the last forecast after the reload"
wait_until 10 value_is state planning "$STATUS" || fail "no search after the reload"
pass "SIGHUP with a good config: runtime rebuilt, replanning on the last forecast and fix"

# --- SIGTERM mid-search ----------------------------------------------------------------------
stop_daemon TERM
log_has 'stop: signal .*: stopping (a search or load is running)' || fail "SIGTERM did not arrive mid-search"
grep -q '"state": "stopped"' "$STATUS" || fail "status.json does not say stopped"
pass "SIGTERM mid-search: clean stop"
echo "all planar daemon checks passed"
