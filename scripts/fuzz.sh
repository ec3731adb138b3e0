#!/usr/bin/env bash
# Runs each libFuzzer harness of tests/fuzz/ for a while on its seed corpus (docs/hardening.md).
#   scripts/fuzz.sh [SECONDS] [FUZZER...]       (default: FUZZ_SECONDS or 60; every fuzzer)
# Environment: FUZZ_BUILD (build-fuzz, configured with -DMEANDER_FUZZ=ON), FUZZ_WORK (where the
# growing corpora and findings go; $FUZZ_BUILD/fuzz-work), FUZZ_PARALLEL=1 (run the fuzzers at
# the same time instead of one after the other), FUZZ_NICE (nice level, 0), FUZZ_TIMEOUT (seconds
# per input before it counts as a hang, 25).
# Exit 1 when any fuzzer found something; each finding is printed with the command that
# reproduces it. The seeds in tests/fuzz/corpus/ are read, never written.
set -uo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-${FUZZ_SECONDS:-60}}
shift || true
BUILD=${FUZZ_BUILD:-build-fuzz}
WORK=${FUZZ_WORK:-$BUILD/fuzz-work}
NICE=${FUZZ_NICE:-0}
# Per input, wall clock: generous, because a starved process on a shared machine is not a hang
# (every input here takes well under a second; a real infinite loop still stops the run).
TIMEOUT=${FUZZ_TIMEOUT:-25}
ALL=(mission_yaml scenario_yaml daemon_yaml telemetry_line status_json netcdf keepout_geojson)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL[@]}")

# Inputs larger than any real file of the kind only slow the search down.
max_len() {
  case $1 in
    telemetry_line) echo 1024 ;;
    netcdf) echo 4096 ;;
    *) echo 4096 ;;
  esac
}

# Every finding aborts: UBSan without recovery, ASan halting, leaks reported at exit.
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

mkdir -p "$WORK/artifacts"
# The netCDF seeds are made from CDL (tests/fuzz/netcdf/) in the classic formats the harness
# feeds to the reader byte for byte.
mkdir -p "$WORK/seeds/netcdf"
for cdl in tests/fuzz/netcdf/*.cdl; do
  base=$(basename "$cdl" .cdl)
  ncgen -k classic -o "$WORK/seeds/netcdf/$base.cdf1.nc" "$cdl" &&
    ncgen -k 64-bit-offset -o "$WORK/seeds/netcdf/$base.cdf2.nc" "$cdl" ||
    { echo "fuzz: ncgen failed on $cdl" >&2; exit 2; }
done

run_one() {
  local t=$1 bin=$BUILD/bin/fuzz_$1
  [ -x "$bin" ] || { echo "fuzz: $bin is missing (build the 'fuzzers' target)" >&2; return 2; }
  mkdir -p "$WORK/corpus/$t"
  local seeds=(tests/fuzz/corpus/$t)
  [ -d "$WORK/seeds/$t" ] && seeds+=("$WORK/seeds/$t")
  # CPU seconds next to wall seconds when /usr/bin/time is there: a niced or crowded run gets
  # less than its wall time, and the figure says how much.
  local timer=()
  [ -x /usr/bin/time ] && timer=(/usr/bin/time -f '%U %S' -o "$WORK/$t.cpu")
  "${timer[@]}" nice -n "$NICE" "$bin" -max_total_time="$SECONDS_EACH" -timeout="$TIMEOUT" -rss_limit_mb=2048 \
    -max_len="$(max_len "$t")" -print_final_stats=1 -artifact_prefix="$WORK/artifacts/$t-" \
    "$WORK/corpus/$t" "${seeds[@]}" >"$WORK/$t.log" 2>&1
  local rc=$?
  local execs
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$WORK/$t.log" | tail -n1)
  if [ $rc -eq 0 ]; then
    local cpu=""
    [ -s "$WORK/$t.cpu" ] && cpu=$(awk '{printf " (%.0f s CPU)", $1 + $2}' "$WORK/$t.cpu")
    echo "fuzz: $t clean: ${execs:-?} inputs in ${SECONDS_EACH} s${cpu}, corpus $(ls "$WORK/corpus/$t" | wc -l) files"
  else
    echo "fuzz: $t FOUND SOMETHING (exit $rc) after ${execs:-?} inputs; log $WORK/$t.log:"
    grep -E 'ERROR|runtime error|undocumented|SUMMARY|Test unit written' "$WORK/$t.log" | head -n 12
    for a in "$WORK/artifacts/$t-"*; do
      [ -e "$a" ] && echo "  reproduce: $bin $a    (minimise: $bin -minimize_crash=1 -runs=10000 $a)"
    done
  fi
  return $rc
}

status=0
if [ "${FUZZ_PARALLEL:-0}" = 1 ]; then
  pids=()
  for t in "${TARGETS[@]}"; do run_one "$t" & pids+=($!); done
  for p in "${pids[@]}"; do wait "$p" || status=1; done
else
  for t in "${TARGETS[@]}"; do run_one "$t" || status=1; done
fi
exit $status
