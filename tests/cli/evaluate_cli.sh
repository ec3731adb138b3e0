#!/usr/bin/env bash
# Command-line tests of `meander evaluate` (docs/evaluation.md), run by CTest:
#   evaluate_cli.sh MEANDER SOURCE_DIR WORK_DIR
# 1. The tiny study gives byte-identical results on 1 and 2 workers (every output but timing.csv).
# 2. Its outputs are well-formed (JSON, CSV, SVG via xmllint when present) and consistent:
#    24 runs, hindsight ratio 1, a ratio for every arrival with an optimum, coverage counts.
# 3. Bad studies exit 2 with a message naming the file and the key.
set -uo pipefail
MEANDER=$1
SRC=$2
WORK=$3
STUDY=$SRC/tests/cli/evaluate/tiny_jet.yaml
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$WORK" && mkdir -p "$WORK"

"$MEANDER" evaluate "$STUDY" --out "$WORK/w1" --workers 1 -q || fail "evaluate --workers 1 exited $?"
"$MEANDER" evaluate "$STUDY" --out "$WORK/w2" --workers 2 >"$WORK/w2.stdout" 2>"$WORK/w2.stderr" ||
  fail "evaluate --workers 2 exited $?"
for f in results.json runs.csv summary.csv report.md success.svg interval_coverage.svg position_coverage.svg \
  arrival_ratio.svg; do
  [ -s "$WORK/w1/$f" ] || fail "no $f"
  cmp -s "$WORK/w1/$f" "$WORK/w2/$f" || fail "$f differs between 1 and 2 workers"
done
[ -s "$WORK/w2/timing.csv" ] || fail "no timing.csv"
grep -q "24 runs on 2 workers" "$WORK/w2.stdout" || fail "stdout does not announce the 24 runs"
grep -q "robust_replan" "$WORK/w2.stdout" || fail "stdout has no table"

python3 - "$WORK/w1" <<'PY' || fail "results are inconsistent"
import csv, json, sys
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
runs = r["runs"]
assert len(runs) == 24, len(runs)
assert [m["name"] for m in r["missions"]] == ["SP1", "SP5"], r["missions"]
assert r["levels"] == ["0 %", "10 %"], r["levels"]
assert len(r["aggregates"]) == 12
for x in runs:
    if x["strategy"] == "hindsight" and x["travel"] is not None:
        assert abs(x["arrival_ratio"] - 1.0) < 1e-12, x
    if x["travel"] is not None and x["optimum_travel"] is not None:
        assert x["arrival_ratio"] is not None, x
    if x["success"]:
        assert x["outcome"] == "goal" and x["travel"] is not None, x
    if x["strategy"] == "straight":
        assert x["promised_travel"] is None and x["interval_covered"] is None, x
    if x["promised_travel"] is not None and x["travel"] is not None:
        lo, hi = x["promised_travel"]
        assert x["interval_covered"] == (lo <= x["travel"] <= hi), x
for a in r["aggregates"]:
    mine = [x for x in runs if x["strategy"] == a["strategy"] and x["level"] == a["level"]]
    assert a["runs"] == len(mine), a
    assert a["successes"] == sum(1 for x in mine if x["success"]), a
    judged = [x for x in mine if x["interval_covered"] is not None]
    assert a["interval_judged"] == len(judged), a
    assert a["interval_covered"] == sum(1 for x in judged if x["interval_covered"]), a
rows = list(csv.DictReader(open(d + "/runs.csv")))
assert len(rows) == 24
summary = list(csv.DictReader(open(d + "/summary.csv")))
assert len(summary) == 12
PY
if command -v xmllint >/dev/null; then
  for f in "$WORK"/w1/*.svg; do xmllint --noout "$f" || fail "$f is not well-formed XML"; done
fi

# A calibrated mission (current_mode calibrated on an error model, averaged along a window): the
# report judges the robust interval coverage against the calibration's target.
CAL=$SRC/tests/cli/evaluate/tiny_calibrated.yaml
"$MEANDER" evaluate "$CAL" --out "$WORK/cal" --workers 2 -q || fail "the calibrated study exited $?"
grep -q "Interval coverage against the target of 95.0 %" "$WORK/cal/report.md" || fail "report.md shows no coverage target"
grep -q "Uncertainty as planned: uncertainty calibrated from 2 error-model fields" "$WORK/cal/report.md" ||
  fail "report.md does not say how the bounds were calibrated"
python3 - "$WORK/cal" <<'PY' || fail "the calibrated study's target is not in its outputs"
import csv, json, sys
d = sys.argv[1]
r = json.load(open(d + "/results.json"))
assert r["interval_coverage_target"] == 0.95, r["interval_coverage_target"]
assert "averaged along tracks of 10 km in 10 h" in r["uncertainty"], r["uncertainty"]
rows = list(csv.DictReader(open(d + "/summary.csv")))
assert [x["interval_coverage_target"] for x in rows] == ["0.9500"], rows
assert len([x for x in r["runs"] if x["strategy"] == "robust_static"]) == 2
PY
# The tiny jet study has no target (relative bounds): the column is empty, the section absent.
grep -q "Interval coverage against the target" "$WORK/w1/report.md" && fail "a study without calibration shows a target"
python3 -c "import csv,sys; rows=list(csv.DictReader(open(sys.argv[1]))); assert all(x['interval_coverage_target']=='' for x in rows)" \
  "$WORK/w1/summary.csv" || fail "a study without calibration has a coverage target in summary.csv"

# Bad input: exit 2, a message naming the file and the key.
bad() {  # name, expected message regex, then the YAML on stdin
  local name=$1 regex=$2 f="$WORK/$1.yaml"
  cat >"$f"
  "$MEANDER" evaluate "$f" --out "$WORK/bad_$name" >"$WORK/$name.out" 2>"$WORK/$name.err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(cat "$WORK/$name.err"))"
  grep -Eq "$regex" "$WORK/$name.err" || fail "$name: stderr does not match '$regex': $(cat "$WORK/$name.err")"
}
M="mission: { file: $SRC/config/examples/jet_sp1.yaml, override: { graph: { spacing: 0.25 } } }"
SIM="simulation: { step: 0.05, end_time: 30, surface_period: 2 }"
bad unknown_key "unknown_key.yaml: truth.rmss: unknown key .*did you mean 'rms'" <<EOF
$M
truth: { rmss: [0.1], length_scale: 1, time_scale: 1 }
$SIM
EOF
bad strategy "strategy.yaml: strategies\[1\]: unknown strategy 'robust_replann'.*did you mean 'robust_replan'" <<EOF
$M
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
strategies: [straight, robust_replann]
$SIM
EOF
bad nominal_mission "nominal_mission.yaml: strategies: robust_static needs a robust search.algorithm" <<EOF
mission: { file: $SRC/config/examples/jet_sp1.yaml, override: { search: { algorithm: ZA*TVE } } }
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
strategies: [robust_static]
$SIM
EOF
bad outside "outside.yaml: missions\[1\].goal: .*outside" <<EOF
$M
missions: [ { start: [1, -3], goal: [9, 3] }, { start: [1, -3], goal: [19, 3] } ]
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
$SIM
EOF
bad impossible_sample "impossible_sample.yaml: sample: only 0 of 3 start/goal pairs" <<EOF
$M
sample: { count: 3, start_box: { x: [1, 2], y: [0, 1] }, goal_box: { x: [1, 2], y: [0, 1] }, min_distance: 50 }
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
$SIM
EOF
bad percent "percent.yaml: truth.rms\[0\]: is relative .* 0.2 for 20 %" <<EOF
$M
truth: { rms: [20], length_scale: 1, time_scale: 1 }
$SIM
EOF
bad geo_units "geo_units.yaml: truth.length_scale: a geographic mission gives this as .length_scale_km." <<EOF
mission: $SRC/config/examples/nj_shelf_hycom.yaml
truth: { rms: [0.1], length_scale: 30000, time_scale_h: 24 }
simulation: { step: 120, end_time: 86400 }
EOF
bad no_sim "no_sim.yaml: simulation: required map is missing" <<EOF
$M
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
EOF
bad missing_mission "missing_mission.yaml: mission: cannot read the mission file 'nowhere.yaml'" <<EOF
mission: nowhere.yaml
truth: { rms: [0.1], length_scale: 1, time_scale: 1 }
$SIM
EOF
sed -e 's/length_km: 10, time_h: 10/length_km: 500, time_h: 10/' -e "s#[.][.]/[.][.]/[.][.]/config#$SRC/config#" "$CAL" |
  bad calibration_window "calibration_window.yaml: .*uncertainty.calibration.window: the window spans [0-9]+ points eastward, the grid has"
"$MEANDER" evaluate "$WORK/does_not_exist.yaml" >/dev/null 2>"$WORK/nofile.err"
[ $? -eq 2 ] && grep -q "does_not_exist.yaml" "$WORK/nofile.err" || fail "a missing study is not exit 2 naming it"
"$MEANDER" evaluate "$STUDY" --workers -1 >/dev/null 2>&1
[ $? -eq 2 ] || fail "--workers -1 is not exit 2"
echo "evaluate CLI: all checks passed"
