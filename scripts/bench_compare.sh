#!/usr/bin/env bash
# Side-by-side `bench paper` and `bench actors` of two builds, taken in turn (before, after,
# before, after, ...) so that slow spells of a shared machine hit both alike. Prints a markdown
# section: per round the Table III wall time summed over the 20 robust runs, the actor
# runtime's costing-pool and departure-scanner speed-ups, the 1-thread overhead and the
# preemption p99, then the medians and the after/before ratios. Counters must be identical.
#   scripts/bench_compare.sh BEFORE_EXE AFTER_EXE [ROUNDS]
set -euo pipefail
before=$1
after=$2
rounds=${3:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Table III's wall column summed; the counters (all but the wall column) as a fingerprint.
paper_wall() { awk -F'|' '/^\| R[A-Z*]*TVE \| SP/ { s += $8 } END { printf "%.3f", s }' "$1"; }
paper_counts() { awk -F'|' '/^\| R[A-Z*]*TVE \| SP/ { print $2 $3 $4 $5 $6 $7 $9 }' "$1" | md5sum | cut -c1-12; }
# From bench actors: the "speed-up, 2 threads vs 1" of the RTVE and scan tables, the 1-thread
# overhead, and the p99 latency on 1 and 2 threads.
actors_figs() {
  awk -F'|' '
    /^## Full RTVE/ { sec = "rtve" } /^## Departure scan/ { sec = "scan" } /^## Preemption/ { sec = "pre" }
    sec == "rtve" && /speed-up, 2 threads vs 1/ { gsub(/[ x]/, "", $3); rtve = $3 }
    sec == "rtve" && /1-thread actor overhead/ { gsub(/[ %+]/, "", $3); over = $3 }
    sec == "scan" && /speed-up, 2 threads vs 1/ { gsub(/[ x]/, "", $3); scan = $3 }
    sec == "pre" && /^\| [12] \|/ { gsub(/ /, "", $2); gsub(/ /, "", $7); p99[$2] = $7 }
    END { printf "%s %s %s %s %s", rtve, scan, over, p99["1"], p99["2"] }' "$1"
}

echo "| round | build | Table III wall s (sum of 20) | Table III counters | costing pool 2 vs 1 thread | scanner 2 vs 1 thread | 1-thread overhead % | preemption p99 ms (1 / 2 threads) |"
echo "|---:|---|---:|---|---:|---:|---:|---|"
for r in $(seq 1 "$rounds"); do
  for which in before after; do
    exe=$before
    [ "$which" = after ] && exe=$after
    "$exe" bench paper >"$tmp/paper_${which}_$r.md"
    "$exe" bench actors >"$tmp/actors_${which}_$r.md"
    read -r rtve scan over p1 p2 <<<"$(actors_figs "$tmp/actors_${which}_$r.md")"
    w=$(paper_wall "$tmp/paper_${which}_$r.md")
    c=$(paper_counts "$tmp/paper_${which}_$r.md")
    echo "$which $w $rtve $scan $over" >>"$tmp/rows"
    echo "| $r | $which | $w | \`$c\` | ${rtve}x | ${scan}x | $over | $p1 / $p2 |"
  done
done
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
echo
echo "| median | before | after | after / before |"
echo "|---|---:|---:|---:|"
for col in 2:"Table III wall s" 3:"costing pool speed-up" 4:"scanner speed-up" 5:"1-thread overhead %"; do
  k=${col%%:*}
  label=${col#*:}
  b=$(awk -v k="$k" '$1 == "before" { print $k }' "$tmp/rows" | median)
  a=$(awk -v k="$k" '$1 == "after" { print $k }' "$tmp/rows" | median)
  ratio=$(awk -v a="$a" -v b="$b" 'BEGIN { if (b != 0) printf "%.3f", a / b; else print "-" }')
  echo "| $label | $b | $a | $ratio |"
done
