#!/usr/bin/env bash
# meander daemon under disk trouble: the output folder replaced by a file, removed, made
# read-only, a full file system, and a log that cannot be written. Each time: a log line with
# the path and the system error, the previous plan's files intact and no temporary left, the
# daemon alive, and recovery on its own (the pending plan written, the failures counted in
# status.json) once the trouble goes.
#
# Root ignores permission bits, so as root the read-only folder is `chattr +i` (skipped, saying
# so, where the file system has no immutable flag); the full disk is a small tmpfs mounted on the
# output folder, only as root and where mount is allowed (skipped otherwise, saying so).
source "$(dirname "$0")/lib.sh"
mkdir -p "$WORK/fc"
CONFIG=$WORK/mission.yaml
STATUS=$WORK/out/status.json
ROUTE=$WORK/out/route.json
MOUNTED=
cleanup() {
  [ -d "$WORK/out" ] && { chattr -i "$WORK/out" 2>/dev/null; chmod u+w "$WORK/out" 2>/dev/null; }
  [ -n "$DAEMON_PID" ] && kill -KILL "$DAEMON_PID" 2>/dev/null
  [ -n "$MOUNTED" ] && { sleep 0.2; umount "$WORK/out" 2>/dev/null; }
}
trap cleanup EXIT
write_config() {  # write_config [LOG LINE]
  cat >"$CONFIG" <<YAML
field:       { kind: meandering_jet }
vehicle:     { speed: 0.5 }
domain:      { x: [0, 10], y: [-4, 4] }
graph:       { spacing: 0.1, connectivity: 16 }
mission:     { start: [1, -3], goal: [9, 3], departure_time: 0 }
daemon:
  forecast_dir: fc
  output_dir: out
  telemetry: { fifo: telemetry.fifo }
  heartbeat_s: 0.2
  poll_ms: 20
${1:-}
YAML
}
write_config
N=0 T=0
# fix: a position fix at the next time (a replan).
fix() { N=$((N + 1)); T=$N.5; send "{\"time\": $T, \"x\": 1.5, \"y\": -2.5}"; }
counter() { local v; v=$(json_value "$1" "$STATUS"); echo "${v:-0}"; }
# broken WHAT: a fix while the folder is broken gives a logged failed write and changes nothing.
broken() {
  local n0 before
  n0=$(grep -c 'plan_not_written: ' "$WORK/daemon.log")
  fix
  wait_until 10 bash -c "[ \$(grep -c 'plan_not_written: ' '$WORK/daemon.log') -gt $n0 ]" ||
    fail "$1: no plan_not_written line after a fix"
  alive || fail "$1: the daemon died"
}
# recovered: the pending plan and status.json reach the folder by themselves.
recovered() {
  wait_until 10 value_is departure_time "$T" "$STATUS" || fail "$1: status.json did not recover (last plan not departing $T)"
  wait_until 10 value_is route_files_written true "$STATUS" || fail "$1: the pending plan was not written"
  grep -q "\"departure_time\": $T" "$ROUTE" || fail "$1: route.json is not the plan made while the folder was broken"
  wait_until 5 no_temp_files || fail "$1: temporary files left"
  alive || fail "$1: the daemon died"
}

# The output folder is first a symbolic link to a folder, so that it can be swapped for a file
# and back in one rename each (a folder missing for an instant, between a mv and a ln, would be
# created again by the daemon: that is the next case).
mkdir "$WORK/out.saved"
ln -s out.saved "$WORK/out"
echo 'not a folder' >"$WORK/notafolder"
start_daemon "$CONFIG"
printf 'field: { kind: meandering_jet, B0: 1.1 }\n' >"$WORK/jet.yaml"
drop "$WORK/jet.yaml" jet.field.yaml
wait_until 10 value_at_least plans_written 1 "$STATUS" || fail "no first plan"
settled || fail "not idle"
pass "plan 1 written"

# --- the output folder replaced by a file ---------------------------------------------------
swap_out() { ln -s "$1" "$WORK/out.link" && mv -T "$WORK/out.link" "$WORK/out"; }
swap_out notafolder
broken "output folder replaced by a file"
grep -q "plan_not_written: cannot write $WORK/out/[a-z.]*: Not a directory" "$WORK/daemon.log" ||
  fail "the failed write does not name the path and the system error"
log_has "output_dir: $WORK/out: is not a folder any more" || fail "the folder's trouble is not logged"
[ "$(cat "$WORK/notafolder")" = 'not a folder' ] || fail "the daemon touched the file that replaced its folder"
swap_out out.saved
recovered "folder back"
log_has "output_recovered: plan 2 written to $WORK/out after 1 failed attempt" || fail "the recovery is not logged"
[ "$(counter output_write_failures)" -ge 1 ] || fail "output_write_failures not counted"
grep -A1 '"last_output_error"' "$STATUS" | grep -q 'Not a directory' || fail "last_output_error does not give the reason"
pass "folder replaced by a file: failed write logged with path and errno, plan 2 written when the folder came back"

# --- the output folder removed: recreated, locked again, the plan written again --------------
rm -rf "$WORK/out"
wait_until 10 test -f "$ROUTE" || fail "the removed output folder was not recreated with the plan"
wait_until 10 test -f "$STATUS" || fail "no status.json in the recreated folder"
log_has "output_dir: $WORK/out: the output folder was gone; created it again" || fail "the recreation is not logged"
grep -q "\"departure_time\": $T" "$ROUTE" || fail "the rewritten route.json is not the last plan"
grep -q '"plan_number": 2' "$ROUTE" || fail "the rewritten plan does not keep its number 2"
wait_until 10 value_at_least plans_rewritten 1 "$STATUS" || fail "plans_rewritten not counted"
[ "$(cat "$WORK/out/.daemon.lock")" = "$DAEMON_PID" ] || fail "the recreated folder's lock does not hold the pid"
"$BIN" daemon --config "$CONFIG" >"$WORK/second.out" 2>&1
[ $? -eq 1 ] && grep -q "another meander daemon (pid $DAEMON_PID)" "$WORK/second.out" ||
  { cat "$WORK/second.out"; fail "a second daemon was not refused on the recreated folder"; }
wait_until 5 no_temp_files || fail "temporary files left"
pass "folder removed: recreated and locked again, plan 2 and status.json written again"

# --- a read-only output folder ---------------------------------------------------------------
settled || fail "not idle"
readonly_on= readonly_off=
if [ "$(id -u)" -ne 0 ]; then
  readonly_on="chmod a-w $WORK/out" readonly_off="chmod u+w $WORK/out"
elif touch "$WORK/probe" && chattr +i "$WORK/probe" 2>/dev/null; then
  chattr -i "$WORK/probe"
  readonly_on="chattr +i $WORK/out" readonly_off="chattr -i $WORK/out"
fi
rm -f "$WORK/probe"
if [ -n "$readonly_on" ]; then
  cp "$ROUTE" "$WORK/route.before"
  failures=$(counter output_write_failures)
  $readonly_on
  broken "read-only folder"
  grep -q "plan_not_written: cannot write $WORK/out/[a-z.]*: \(Permission denied\|Operation not permitted\)" "$WORK/daemon.log" ||
    fail "the read-only folder's failed write does not give the system error"
  wait_until 10 log_has "status_not_written: cannot write $WORK/out/status.json" || fail "the heartbeat's failure is not logged"
  cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed in a read-only folder"
  $readonly_off
  recovered "read-only folder writable again"
  [ "$(counter output_write_failures)" -gt "$failures" ] || fail "the read-only failures are not counted"
  log_has "output_recovered: $WORK/out/status.json: written again after" || fail "status.json's recovery is not logged"
  pass "read-only folder ($readonly_on): failures logged and counted, route.json kept, recovered"
else
  echo "SKIP: read-only folder: running as root on a file system without chattr +i"
fi

# --- a full file system ----------------------------------------------------------------------
if [ "$(id -u)" -eq 0 ] && mkdir -p "$WORK/probe" && mount -t tmpfs -o size=64k tmpfs "$WORK/probe" 2>/dev/null; then
  umount "$WORK/probe"
  rmdir "$WORK/probe"
  stop_daemon TERM
  mv "$WORK/out" "$WORK/out.disk"
  mkdir "$WORK/out"
  mount -t tmpfs -o size=2m tmpfs "$WORK/out" || fail "could not mount the small tmpfs"
  MOUNTED=1
  cp -a "$WORK/out.disk/." "$WORK/out/"
  start_daemon "$CONFIG"
  wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "no status.json from the daemon on the tmpfs"
  wait_until 10 value_is departure_time "$T" "$STATUS" || fail "the restart on the tmpfs did not replan from the last fix"
  settled || fail "not idle"
  cp "$ROUTE" "$WORK/route.before"
  failures=$(counter output_write_failures)
  dd if=/dev/zero of="$WORK/out/filler" bs=4k 2>/dev/null  # until the file system is full
  [ "$(df --output=avail -k "$WORK/out" | tail -n1 | tr -d ' ')" -eq 0 ] || fail "the tmpfs is not full"
  broken "full disk"
  grep -q "plan_not_written: cannot write $WORK/out/[a-z.]*: No space left on device" "$WORK/daemon.log" ||
    fail "the full disk's failed write does not give ENOSPC and the path"
  wait_until 10 log_has "status_not_written: cannot write $WORK/out/status.json: No space left on device" ||
    fail "the heartbeat's ENOSPC is not logged"
  cmp -s "$ROUTE" "$WORK/route.before" || fail "route.json changed on a full disk"
  ! ls -A "$WORK/out" | grep -q '\.tmp\.' || fail "a failed write left its temporary on the full disk"
  grep -q '"status": "found"' "$ROUTE" || fail "route.json is not whole"
  rm "$WORK/out/filler"
  recovered "space again"
  [ "$(counter output_write_failures)" -gt "$failures" ] || fail "the full-disk failures are not counted"
  grep -A1 '"last_output_error"' "$STATUS" | grep -q 'No space left on device' || fail "last_output_error does not say ENOSPC"
  pass "full disk (tmpfs 2 MiB): ENOSPC logged with the path, route.json whole and kept, no temporary, recovered"

  # A disk that fills half-way through a plan: room for plot.svg's temporary (written first)
  # and one page more, so a later file of the same plan fails and the temporaries already
  # written must go too, the old plot.svg staying beside the old route.json.
  settled || fail "not idle"
  cp "$ROUTE" "$WORK/route.before"
  cp "$WORK/out/plot.svg" "$WORK/plot.before"
  plot_pages=$(( ($(stat -c %s "$WORK/out/plot.svg") + 4095) / 4096 ))
  avail=$(df --output=avail -B4096 "$WORK/out" | tail -n1 | tr -d ' ')
  dd if=/dev/zero of="$WORK/out/filler" bs=4096 count=$(( avail - plot_pages - 1 )) 2>/dev/null
  broken "disk full half-way through a plan"
  last=$(grep 'plan_not_written: ' "$WORK/daemon.log" | tail -n1)
  case $last in
    *"/out/route.csv: No space"* | *"/out/route.json: No space"*) midway=1 ;;
    *"/out/plot.svg: No space"*) midway= ;;
    *) fail "unexpected failure: $last" ;;
  esac
  wait_until 5 no_temp_files || fail "a plan that failed half-way left its temporaries"
  cmp -s "$ROUTE" "$WORK/route.before" && cmp -s "$WORK/out/plot.svg" "$WORK/plot.before" ||
    fail "a plan that failed half-way replaced some of the previous plan's files"
  rm "$WORK/out/filler"
  recovered "space again after a half-way failure"
  if [ -n "$midway" ]; then
    pass "disk full half-way through a plan (${last##*cannot write }): its written temporaries removed, the previous plan's files all kept, recovered"
  else
    pass "disk full half-way: the new plot.svg did not fit (it grew a page), so this ran as a plain full disk; files kept, recovered"
  fi
  stop_daemon TERM
  umount "$WORK/out" && MOUNTED=
  rm -rf "$WORK/out"
  mv "$WORK/out.disk" "$WORK/out"
else
  rmdir "$WORK/probe" 2>/dev/null
  echo "SKIP: full disk: needs root and permission to mount a tmpfs"
  stop_daemon TERM
fi

# --- a log that cannot be written (/dev/full): the daemon plans on, stderr says so -----------
ln -s /dev/full "$WORK/full.log"
write_config "  log: full.log"
start_daemon "$CONFIG"
wait_until 10 bash -c "grep -q '\"pid\": $DAEMON_PID' '$STATUS'" || fail "no status.json with the log on /dev/full"
wait_until 10 log_has "log_not_written: $WORK/full.log: No space left on device" || fail "stderr does not say the log cannot be written"
written=$(counter plans_written)
fix
wait_until 10 value_is departure_time "$T" "$STATUS" || fail "no plan while the log cannot be written"
wait_until 10 value_at_least log_write_failures 1 "$STATUS" || fail "log_write_failures not counted"
[ "$(grep -c 'log_not_written' "$WORK/daemon.log")" -eq 1 ] || fail "the stderr note about the log is not limited to one a minute"
pass "log on /dev/full: planning goes on, $(counter log_write_failures) lost lines counted, one note on stderr"
stop_daemon TERM
value_is state stopped "$STATUS" || fail "not stopped"
echo "all disk-trouble checks passed"
