#!/usr/bin/env bash
# The whole `meander plan` on a badly and a well chunked forecast file (issue 11, "Done when":
# on the badly chunked file the whole plan runs in about the time of the well-chunked one).
# Writes the two Copernicus-layout files of scripts/bench_forecast_read.py (netCDF4-python, an
# independent writer; about 80 MB) into OUTDIR unless they are there, copies the mission
# scripts/bench_plan_chunking.yaml next to them (once per file), then runs `meander plan` on
# each RUNS times, interleaved (good, bad, good, bad, ...), one process per run under
# /usr/bin/time -v, and prints the medians: wall time from process start to exit, the
# reading and searching stages (meander plan -v's stage lines, 0.1 s resolution) and the
# peak RSS.
#
#   scripts/bench_plan_chunking.sh OUTDIR [RUNS]          (RUNS default 5)
#
# Needs /usr/bin/python3 with netCDF4 (python3-netcdf4; not a pyenv python) and /usr/bin/time.
# MEANDER=path picks another build's binary (default build/bin/meander). KEEP=1 keeps the files.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:?usage: scripts/bench_plan_chunking.sh OUTDIR [RUNS]}
runs=${2:-5}
[[ $runs =~ ^[1-9][0-9]*$ ]] || { echo "bench_plan_chunking.sh: RUNS must be a positive whole number (got '$runs')" >&2; exit 2; }
meander=${MEANDER:-$here/build/bin/meander}
[[ -x $meander ]] || { echo "bench_plan_chunking.sh: $meander is not an executable (build it, or set MEANDER)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "bench_plan_chunking.sh: /usr/bin/time is missing (apt-get install time)" >&2; exit 2; }
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
if [[ ! -f $dir/cop_good.nc || ! -f $dir/cop_bad.nc ]]; then
  echo "# writing cop_good.nc and cop_bad.nc into $dir with netCDF4-python ..." >&2
  /usr/bin/python3 "$here/scripts/bench_forecast_read.py" write-copernicus "$dir"
fi
cp "$here/scripts/bench_plan_chunking.yaml" "$dir/plan_good.yaml"
sed 's/files: \[cop_good\.nc\]/files: [cop_bad.nc]/' "$here/scripts/bench_plan_chunking.yaml" >"$dir/plan_bad.yaml"
grep -q 'files: \[cop_bad\.nc\]' "$dir/plan_bad.yaml" || { echo "bench_plan_chunking.sh: could not point the mission at cop_bad.nc" >&2; exit 1; }

run() {  # good|bad -> "wall_s read_s search_s rss_mib"
  local which=$1 out
  out=$(/usr/bin/time -v "$meander" plan -v --config "$dir/plan_$which.yaml" --out "$dir/out_$which" 2>&1 >"$dir/stdout_$which.txt") || {
    echo "bench_plan_chunking.sh: meander plan on cop_$which.nc failed:" >&2; echo "$out" >&2; exit 1; }
  grep -q 'status       found' "$dir/stdout_$which.txt" || { echo "bench_plan_chunking.sh: no route on cop_$which.nc" >&2; exit 1; }
  local wall rss read search
  wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' <<<"$out" |
         awk -F: '{s = 0; for (i = 1; i <= NF; ++i) s = s * 60 + $i; print s}')
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): \([0-9]*\)/\1/p' <<<"$out")
  read=$(sed -n 's/.*reading the forecast: done in \([0-9.]*\) s.*/\1/p' <<<"$out")
  search=$(sed -n 's/.*searching ([^)]*): done in \([0-9.]*\) s.*/\1/p' <<<"$out")
  [[ -n $wall && -n $rss && -n $read && -n $search ]] || { echo "bench_plan_chunking.sh: cannot parse: $out" >&2; exit 1; }
  echo "$wall $read $search $((rss / 1024))"
}

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

echo "# whole-plan benchmark: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start"
echo "# $(git -C "$here" log -1 --format='%h %s' 2>/dev/null); $meander; medians of $runs interleaved runs"
declare -A col
for ((r = 0; r < runs; ++r)); do
  for which in good bad; do
    read -r w rd s m < <(run "$which")
    col[$which.wall]+="$w "; col[$which.read]+="$rd "; col[$which.search]+="$s "; col[$which.rss]+="$m "
  done
done
med() { tr ' ' '\n' <<<"${col[$1]}" | grep . | median; }
echo "| file | chunks of uo, vo | plan wall s | reading the forecast s | searching s | peak RSS MiB |"
echo "|---|---|---:|---:|---:|---:|"
echo "| cop_good.nc | (1, 12, 55, 73) | $(med good.wall) | $(med good.read) | $(med good.search) | $(med good.rss) |"
echo "| cop_bad.nc | (240, 12, 28, 37) | $(med bad.wall) | $(med bad.read) | $(med bad.search) | $(med bad.rss) |"
awk -v g="$(med good.wall)" -v b="$(med bad.wall)" -v gr="$(med good.read)" -v br="$(med bad.read)" \
  'BEGIN {printf "# bad / good: whole plan %.2f, reading %.2f\n", b / g, br / gr}'
echo "# load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
[[ -n ${KEEP:-} ]] || rm -f "$dir/cop_good.nc" "$dir/cop_bad.nc"
