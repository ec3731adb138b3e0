#!/usr/bin/env bash
# Reading forecast files: Meander's reader against netCDF4-python and xarray on the same
# files and the same subset (issue 11). Writes the files with netCDF4-python (an independent
# writer; about 1.3 GB in DIR), runs every reader REPEAT times interleaved (one process per
# run, under /usr/bin/time -v), prints the median read seconds (each reader's own timer, from
# open to unpacked float arrays of u and v) and the median peak RSS, then deletes the files.
#
#   scripts/bench_forecast_read.sh [DIR] [REPEAT]        (default /tmp/meander_bench_read, 5)
#
# Needs build/bin/forecast_read_bench, /usr/bin/python3 with netCDF4 and, for the xarray
# column, python3-xarray (apt-get install -y python3-xarray). OLD_READER=path adds a column
# for another build of forecast_read_bench (e.g. one built from the slice-by-slice reader).
# KEEP=1 keeps the files.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-/tmp/meander_bench_read}
repeat=${2:-5}
meander=${MEANDER_READER:-$here/build/bin/forecast_read_bench}
py=/usr/bin/python3
helper=$here/scripts/bench_forecast_read.py
mkdir -p "$dir"
if [[ ! -f $dir/hycom_big.nc ]]; then
  echo "# writing the files into $dir with netCDF4-python ..." >&2
  "$py" "$helper" write "$dir"
fi

tools=(meander)
[[ -n ${OLD_READER:-} ]] && tools+=(meander_old)
tools+=(netcdf4)
"$py" -c "import xarray" 2>/dev/null && tools+=(xarray)

# name | file | subset arguments (lon_min lon_max lat_min lat_max [depth_max])
cases=(
  "3x4 deg box, 12 depths, 480 h; chunks (1,12,55,73)|cop_good.nc|-70.5 -66.5 38.25 41.25"
  "same box; chunks 240 times deep (240,12,28,37)|cop_bad.nc|-70.5 -66.5 38.25 41.25"
  "400x400x40x48 shorts, whole file|hycom_big.nc|"
  "same file, 1/16 box, depths <= 100 m|hycom_big.nc|291 295 42 46 100"
)

run() {  # tool file args... -> "seconds rss_mib"
  local tool=$1 file=$2
  shift 2
  local out
  case $tool in
    meander) out=$(/usr/bin/time -v "$meander" "$dir/$file" "$@" 2>&1) ;;
    meander_old) out=$(/usr/bin/time -v "$OLD_READER" "$dir/$file" "$@" 2>&1) ;;
    *) out=$(/usr/bin/time -v "$py" "$helper" read "$tool" "$dir/$file" "$@" 2>&1) ;;
  esac
  local s rss
  s=$(sed -n 's/^seconds \([0-9.]*\).*/\1/p' <<<"$out")
  rss=$(sed -n 's/.*Maximum resident set size (kbytes): \([0-9]*\)/\1/p' <<<"$out")
  [[ -n $s && -n $rss ]] || { echo "$tool $file failed: $out" >&2; exit 1; }
  echo "$s $((rss / 1024))"
}

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

echo "# forecast read benchmark: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at start"
echo "# $(git -C "$here" log -1 --format='%h %s' 2>/dev/null); medians of $repeat interleaved runs"
header="| case |"; rule="|---|"
for t in "${tools[@]}"; do header+=" $t s | $t MiB |"; rule+="---:|---:|"; done
echo "$header"
echo "$rule"
for c in "${cases[@]}"; do
  IFS='|' read -r name file args <<<"$c"
  declare -A secs=() mibs=()
  for ((r = 0; r < repeat; ++r)); do
    for t in "${tools[@]}"; do
      # shellcheck disable=SC2086
      read -r s m < <(run "$t" "$file" $args)
      secs[$t]+="$s "
      mibs[$t]+="$m "
    done
  done
  line="| $name |"
  for t in "${tools[@]}"; do
    line+=" $(tr ' ' '\n' <<<"${secs[$t]}" | grep . | median) |"
    line+=" $(tr ' ' '\n' <<<"${mibs[$t]}" | grep . | median) |"
  done
  echo "$line"
  unset secs mibs
done
echo "# load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
[[ -n ${KEEP:-} ]] || rm -f "$dir"/cop_good.nc "$dir"/cop_bad.nc "$dir"/hycom_big.nc
