#!/usr/bin/env bash
# Runs every shipped example mission and scenario and writes their outputs, with the fields that
# depend on the wall clock removed, into DIR. Two trees made by two builds compare with
# `diff -r`: a restructure that keeps behaviour leaves them byte-identical.
#   scripts/golden_outputs.sh BUILD_DIR OUT_DIR
set -euo pipefail
bin=$(cd "$1" && pwd)/bin/meander
out=$2
top=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out"; mkdir -p "$out"
run() {  # name, then the meander arguments
  local name=$1; shift
  local dir="$out/$name"; mkdir -p "$dir"
  set +e
  (cd "$top" && "$bin" "$@" --out "$dir") >"$dir/stdout.txt" 2>"$dir/stderr.txt"
  echo "exit $?" >"$dir/exit.txt"
  set -e
}
run plan_default plan
for f in "$top"/config/examples/*.yaml; do
  n=$(basename "$f" .yaml)
  run "plan_$n" plan --config "$f"
  run "plan_${n}_rtve" plan --config "$f" --algorithm RTVE
done
run scan_jet_sp1 scan --config "$top/config/examples/jet_sp1.yaml" --window 0 4 --steps 5
run scan_nj_hycom scan --config "$top/config/examples/nj_shelf_hycom.yaml" --window 0 86400 --steps 4
for f in "$top"/config/scenarios/*.yaml; do
  run "scenario_$(basename "$f" .yaml)" scenario "$f"
done
# Wall-clock fields: route.json's wall_time_s, the "wall" objects of scenario logs, the
# "... in N s" of summaries and plots, the forecast's age "now" in plan summaries, and the
# absolute output folder.
find "$out" -type f | while read -r f; do
  sed -i -E -e 's/"wall_time_s": [^,}]*/"wall_time_s": WALL/g' \
            -e 's/,"wall":\{[^}]*\}//g' \
            -e 's/ in [0-9.]+ s/ in WALL s/g' \
            -e 's/, [0-9.]+ [hd] (before|after) now$/, WALL now/' \
            -e "s/, [0-9.]+ s$/, WALL s/" -e "s/\"(elapsed_s|searches_abandoned|plans_superseded)\": [0-9.e+-]+/\"\1\": WALL/" -e "s#$out#OUT#g" "$f"
done
echo "wrote $(find "$out" -type f | wc -l) files into $out"
