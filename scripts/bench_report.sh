#!/usr/bin/env bash
# Regenerates docs/benchmarks.md from `meander bench paper|throughput|accuracy|forecast|actors`.
# bench forecast writes a 1.2 GB netCDF file to the temporary directory and removes it.
# Run on a quiet machine: the figures are wall times on one thread.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/bin/meander}
out=docs/benchmarks.md
{
  echo "# Benchmarks"
  echo
  echo "Produced by \`scripts/bench_report.sh\` (which runs \`$exe bench paper\`, \`bench throughput\`"
  echo "\`bench accuracy\`, \`bench forecast\` and \`bench actors\`) on $(date -u +%Y-%m-%d). Machine: $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GiB;"
  echo "the benchmarks use one thread except \`bench actors\`. Release build (-O2). Counters are deterministic; wall times"
  echo "vary by a few per cent between runs."
  echo
  echo "Our benchmark, not the paper's (it does not publish its start positions): goal (9, 3), starts"
  echo "SP1 (1, -3), SP2 (1, 1), SP3 (4, -2), SP4 (5.5, 3), SP5 (8, -1), departure 0, domain"
  echo "[0, 10] x [-4, 4], spacing 0.1 (101 x 81 vertices), 16 neighbours, V = 0.5, jet defaults."
  echo
  cat <<'NOTES'
How to read it:

- **Table III.** RCFC counts ufunc calls (robust edge costings), CFC wfunc calls, CMC field
  evaluations. Our RTVE costs about 7.5 edges per vertex (the paper's about 1.5; its grid and
  counting are not published), so absolute counts differ from the paper's; the ratios are the
  comparison that carries over.
- **Savings.** RZA*TVE needs 8 to 23 times fewer cost-function calls than RTVE here (the paper
  reports 6 to 200), and all four robust methods return the same route and interval.
- **Variance study.** The intervals widen with the variance. SP1, which must cross the jet's
  core, has a robust route up to 10 % and none at 15 % (the paper: none above 5 %); SP2 has one
  at every variance, as in the paper.
- **Convergence.** 16 and 32 neighbours differ by 0.6 to 5.5 %: the 32-neighbour graph follows the
  optimal curved tracks more closely. Halving the spacing changes the 16-neighbour answer by
  0.02 % (SP1) to 2 % (SP5, whose route runs along the jet).
- **Throughput.** "jet velocity" is the raw current model; "CMC inside wfunc" includes the
  integrator's work per sample.
- **Actors.** The only benchmark with two threads, on the real CAF scheduler. The departure
  scanner parallelises whole searches. The costing pool parallelises edge costing: one expansion
  is only about 70 us of work, so the coordinator costs the next 8 queued vertices' edges in the
  same round (speculative look-ahead, exact: docs/algorithms.md) and keeps a second round in
  flight; "look-ahead used / costed" shows how much of that work the search used. Both thread
  counts use the same, automatic, settings. On this shared virtual machine single runs vary by
  up to 20 %: each figure is the best of three.
- **Forecast.** The regional file is the issue's size (400 x 400 points, 40 depths, 48 times).
  "grid held" is the float velocity data the reader returns; a mission reads only its box, depths
  and times, and each dive-profile field keeps only its band average (the 3-D grid is freed
  after the fields are built).

NOTES
  echo
  "$exe" bench paper | sed 's/^# /    /'
  echo
  "$exe" bench throughput | sed 's/^# /    /'
  echo
  "$exe" bench accuracy | sed 's/^# /    /'
  echo
  "$exe" bench forecast | sed 's/^# /    /'
  echo
  "$exe" bench actors | sed 's/^# /    /'
  # Side-by-side comparisons of two builds (scripts/bench_compare.sh) are kept as they were.
  if [ -f "$out" ]; then sed -n '/^## Before and after:/,$p' "$out"; fi
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out"
