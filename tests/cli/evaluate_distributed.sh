#!/usr/bin/env bash
# `meander evaluate` across processes (docs/evaluation.md "Across machines"), run by CTest:
#   evaluate_distributed.sh MEANDER SOURCE_DIR WORK_DIR
# Worker nodes on loopback (--serve 0: the port they print), a coordinator (--nodes):
# 1. two nodes, one killed with SIGKILL mid-study: exit 0, every output but timing.csv
#    byte-identical to a local --workers 1 run, timing.csv lists every run once, the log counts
#    the lost node and the re-run;
# 2. a node that falls silent (SIGSTOP) is dropped after --node-timeout, and with every node
#    lost the coordinator finishes the study itself; a node and a local worker together;
# 3. a node with another study, a node that is not listening, bad options: exit 2 and a clear
#    message; TLS with a private CA (when built with libcaf_openssl), refusing peers without a
#    certificate from it; a node stops on SIGTERM with exit 0.
# Every wait is bounded. The machine may have 2 cores: nodes have 1 worker each.
set -uo pipefail
MEANDER=$1
SRC=$2
WORK=$3
STUDY=$SRC/tests/cli/evaluate/tiny_jet.yaml
OUTPUTS="results.json runs.csv summary.csv report.md success.svg interval_coverage.svg position_coverage.svg arrival_ratio.svg"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -CONT "$p" 2>/dev/null; kill -9 "$p" 2>/dev/null; done
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.err; do [ -s "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }; done
  exit 1
}
rm -rf "$WORK" && mkdir -p "$WORK"
T="timeout 120"

# start_node NAME STUDY [options]: starts a node in the background; sets NODE_PID and NODE_PORT.
start_node() {
  local name=$1 study=$2
  shift 2
  "$MEANDER" evaluate "$study" --serve 0 --workers 1 "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  NODE_PID=$!
  PIDS+=("$NODE_PID")
  for _ in $(seq 300); do
    grep -q " on 127.0.0.1:[0-9]* with" "$WORK/$name.out" 2>/dev/null && break
    kill -0 "$NODE_PID" 2>/dev/null || fail "node $name exited: $(cat "$WORK/$name.err")"
    sleep 0.1
  done
  NODE_PORT=$(sed -n 's/.* on 127\.0\.0\.1:\([0-9]*\) with.*/\1/p' "$WORK/$name.out")
  [ -n "$NODE_PORT" ] || fail "node $name did not print its port"
}
# wait_for FILE REGEX COUNT: until FILE has COUNT lines matching REGEX (at most 60 s).
wait_for() {
  for _ in $(seq 3000); do
    [ "$(grep -cE "$2" "$1" 2>/dev/null)" -ge "$3" ] && return 0
    sleep 0.02
  done
  fail "timed out waiting for $3 x '$2' in $1"
}
same_as_local() {  # DIR
  for f in $OUTPUTS; do
    cmp -s "$WORK/local/$f" "$1/$f" || fail "$1/$f differs from the local run's"
  done
}
timing_once() {  # DIR NODE_REGEX: every run exactly once, each with a node matching NODE_REGEX
  python3 - "$1/timing.csv" "$2" <<'PY' || fail "$1/timing.csv does not list every run once"
import csv, re, sys
rows = [l for l in open(sys.argv[1]) if not l.startswith("#")]
r = list(csv.DictReader(rows))
keys = [(x["mission"], x["level"], x["truth"], x["strategy"]) for x in r]
assert len(r) == 24 and len(set(keys)) == 24, (len(r), len(set(keys)))
bad = [x["node"] for x in r if not re.fullmatch(sys.argv[2], x["node"])]
assert not bad, bad
PY
}

"$MEANDER" evaluate "$STUDY" --out "$WORK/local" --workers 1 -q || fail "the local run exited $?"

# 1. Two nodes; B is killed mid-study. B is first stopped after two runs, so that it still holds
# an unanswered run when the coordinator is half done, then killed: SIGKILL, no goodbye.
start_node a "$STUDY"
A_PID=$NODE_PID A_PORT=$NODE_PORT
start_node b "$STUDY"
B_PID=$NODE_PID B_PORT=$NODE_PORT
$T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$A_PORT,127.0.0.1:$B_PORT" --out "$WORK/kill" \
  >"$WORK/kill.out" 2>"$WORK/kill.err" &
C=$!
PIDS+=("$C")
wait_for "$WORK/b.err" "run [0-9]+ done" 2
kill -STOP "$B_PID"
wait_for "$WORK/kill.err" "10 of 24 runs done" 1
kill -0 "$C" 2>/dev/null || fail "the coordinator ended before the node was killed"
kill -9 "$B_PID"
wait "$C"
rc=$?
[ $rc -eq 0 ] || fail "coordinator with a killed node exited $rc"
same_as_local "$WORK/kill"
timing_once "$WORK/kill" "127\.0\.0\.1:($A_PORT|$B_PORT)"
grep -q "lost the node 127.0.0.1:$B_PORT (its connection closed" "$WORK/kill.err" || fail "no lost-node line"
grep -Eq "24 runs: [0-9]+ on 127.0.0.1:$A_PORT, [0-9]+ on 127.0.0.1:$B_PORT, 0 here; 1 node lost, 1 run re-run, 0 duplicate results dropped" \
  "$WORK/kill.err" || fail "the coordinator's summary does not count 1 lost node and 1 re-run: $(tail -1 "$WORK/kill.err")"
grep -q ",127.0.0.1:$B_PORT$" "$WORK/kill/timing.csv" || fail "the killed node ran nothing before it died"

# 2a. One node that falls silent (stopped, its connection open): dropped after the node timeout;
# with no node left the coordinator runs the rest itself.
start_node s "$STUDY" --node-timeout 2
S_PID=$NODE_PID S_PORT=$NODE_PORT
$T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$S_PORT" --node-timeout 2 --out "$WORK/silent" \
  >"$WORK/silent.out" 2>"$WORK/silent.err" &
C=$!
PIDS+=("$C")
wait_for "$WORK/s.err" "run [0-9]+ done" 2
kill -STOP "$S_PID"
wait "$C"
rc=$?
kill -9 "$S_PID"
[ $rc -eq 0 ] || fail "coordinator with a silent node exited $rc"
same_as_local "$WORK/silent"
timing_once "$WORK/silent" "127\.0\.0\.1:$S_PORT|local"
grep -q "every node is lost: running the remaining" "$WORK/silent.err" || fail "no local fallback line"
grep -q ",local$" "$WORK/silent/timing.csv" || fail "nothing ran locally after the node was lost"

# 2b. A node and one local worker together.
$T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$A_PORT" --workers 1 --out "$WORK/mixed" \
  >"$WORK/mixed.out" 2>"$WORK/mixed.err" || fail "node + local worker exited $?"
same_as_local "$WORK/mixed"
timing_once "$WORK/mixed" "127\.0\.0\.1:$A_PORT|local"
grep -q "0 nodes lost, 0 runs re-run" "$WORK/mixed.err" || fail "mixed run: unexpected losses"

# 3. A node with another study (another seed): exit 2, naming the node and the fingerprints.
sed -e "s|file: ../../../config/examples/jet_sp1.yaml|file: $SRC/config/examples/jet_sp1.yaml|" -e "s/seed: 5/seed: 6/" \
  "$STUDY" >"$WORK/other.yaml"
start_node o "$WORK/other.yaml"
O_PID=$NODE_PID O_PORT=$NODE_PORT
$T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$O_PORT" --out "$WORK/other" >/dev/null 2>"$WORK/other.err"
rc=$?
[ $rc -eq 2 ] || fail "a node with another study: exit $rc, expected 2"
grep -q "the node 127.0.0.1:$O_PORT runs another study" "$WORK/other.err" || fail "no clear message: $(cat "$WORK/other.err")"
[ ! -e "$WORK/other/results.json" ] || fail "results were written with a node of another study"
wait_for "$WORK/o.err" "a coordinator with another study .* will be refused" 1

# A node that is not listening (the killed node's port).
$T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$B_PORT" --out "$WORK/none" >/dev/null 2>"$WORK/none.err"
rc=$?
[ $rc -eq 2 ] || fail "a node that is not listening: exit $rc, expected 2"
grep -q "cannot reach the node 127.0.0.1:$B_PORT" "$WORK/none.err" || fail "no clear message: $(cat "$WORK/none.err")"

# Bad options: exit 2 naming the option.
bad() {  # name, regex, args...
  local name=$1 regex=$2
  shift 2
  $T "$MEANDER" evaluate "$STUDY" "$@" >/dev/null 2>"$WORK/$name.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(cat "$WORK/$name.err"))"
  grep -Eq -- "$regex" "$WORK/$name.err" || fail "$name: stderr does not match '$regex': $(cat "$WORK/$name.err")"
}
bad port_in_use "--serve $A_PORT: cannot listen on 127.0.0.1 port $A_PORT" --serve "$A_PORT"
bad bind_address "--bind: 'localhostt' is not an IP address" --serve 0 --bind localhostt
bad bind_alone "--bind requires --serve" --bind 127.0.0.1
bad serve_and_nodes "--nodes excludes --serve|--serve excludes --nodes" --serve 0 --nodes 127.0.0.1:1
bad serve_range "--serve" --serve 70000
bad no_port "--nodes: '127.0.0.1' has no port" --nodes 127.0.0.1
bad zero_port "--nodes: '127.0.0.1:0': the port must be a number from 1 to 65535" --nodes 127.0.0.1:0
bad twice "--nodes: '127.0.0.1:9' is listed twice" --nodes 127.0.0.1:9,127.0.0.1:9
bad empty_entry "--nodes: an empty entry" --nodes "127.0.0.1:9,"

# TLS (--tls DIR, when built with libcaf_openssl and the openssl tool is here): a private CA, one
# certificate signed by it and a rogue self-signed one. The TLS node serves a TLS coordinator
# with the same results; a plain coordinator, a rogue certificate, and TLS towards a plain node
# are refused at the handshake (exit 2).
"$MEANDER" evaluate "$STUDY" --serve 0 --tls "$WORK/no_tls_dir" >/dev/null 2>"$WORK/tls_probe.err"
if grep -q "built without libcaf_openssl" "$WORK/tls_probe.err"; then
  echo "evaluate distributed: --tls not built (no libcaf_openssl): TLS checks skipped"
elif ! command -v openssl >/dev/null; then
  echo "evaluate distributed: no openssl tool: TLS checks skipped"
else
  grep -q -- "--tls: cannot read $WORK/no_tls_dir/cert.pem" "$WORK/tls_probe.err" || fail "--tls without files: $(cat "$WORK/tls_probe.err")"
  K="$WORK/tls"
  mkdir -p "$K/good" "$K/rogue"
  ( cd "$K" &&
    openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out good/ca.pem -days 2 -subj "/CN=meander test CA" &&
    openssl req -newkey rsa:2048 -nodes -keyout good/key.pem -out node.csr -subj "/CN=meander node" &&
    openssl x509 -req -in node.csr -CA good/ca.pem -CAkey ca.key -CAcreateserial -out good/cert.pem -days 2 &&
    openssl req -x509 -newkey rsa:2048 -nodes -keyout rogue/key.pem -out rogue/cert.pem -days 2 -subj "/CN=rogue" &&
    cp good/ca.pem rogue/ca.pem ) >"$WORK/openssl.log" 2>&1 || fail "openssl could not make the test certificates"
  start_node t "$STUDY" --tls "$K/good"
  T_PID=$NODE_PID T_PORT=$NODE_PORT
  $T "$MEANDER" evaluate "$STUDY" --nodes "127.0.0.1:$T_PORT" --tls "$K/good" --out "$WORK/tls_run" \
    >/dev/null 2>"$WORK/tls_run.err" || fail "TLS coordinator exited $?"
  same_as_local "$WORK/tls_run"
  bad tls_plain "cannot reach the node 127.0.0.1:$T_PORT" --nodes "127.0.0.1:$T_PORT" --node-timeout 10
  bad tls_rogue "cannot reach the node 127.0.0.1:$T_PORT" --nodes "127.0.0.1:$T_PORT" --node-timeout 10 --tls "$K/rogue"
  bad tls_to_plain "cannot reach the node 127.0.0.1:$A_PORT" --nodes "127.0.0.1:$A_PORT" --node-timeout 10 --tls "$K/good"
  kill -TERM "$T_PID"
  wait "$T_PID" || fail "the TLS node exited $? on SIGTERM"
fi
bad tls_local "--tls is for --serve or --nodes" --tls "$WORK"

# A node stops on SIGTERM with exit 0.
kill -TERM "$A_PID" "$O_PID"
for p in "$A_PID" "$O_PID"; do
  for _ in $(seq 300); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$p" 2>/dev/null && fail "a node did not stop within 30 s of SIGTERM"
  wait "$p"
  rc=$?
  [ $rc -eq 0 ] || fail "a node exited $rc on SIGTERM"
done
grep -q "SIGTERM: stopping" "$WORK/a.err" || fail "node a did not log its stop"
echo "evaluate distributed: all checks passed"
