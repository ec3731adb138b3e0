#!/usr/bin/env bash
# Sanitizer runs of the test suite (docs/hardening.md).
#   scripts/sanitize.sh asan [--ci]   ASan+UBSan, build-asan/: the whole suite
#                                     (--ci: the domain, config, forecast, report, scenario and
#                                     daemon-input tests, none of which link CAF)
#   scripts/sanitize.sh tsan [--ci]   ThreadSanitizer, build-tsan/: the actor, runtime, session
#                                     and daemon tests (--ci: actor and runtime tests only)
# Compiler: clang++ when present (UBSan's null and vptr checks stay on outside CAF's headers),
# else c++ with those two checks off everywhere. ccache is used when installed (SAN_CCACHE=0:
# not). Environment:
# JOBS (build and ctest parallelism, nproc), NICE (nice level of the build, 0), SAN_BUILD (the
# build folder), SAN_CMAKE_ARGS (more cache settings: CI builds the reduced ASan run in the
# fuzzers' folder with -DMEANDER_FUZZ=ON, so the libraries are compiled once for both).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-}
ci=${2:-}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
NICE=${NICE:-0}
SRC=$PWD
case $mode in
  asan)
    build=build-asan sanitize=address,undefined
    if [ "$ci" = --ci ]; then
      targets=(domain_tests config_tests forecast_tests gridded_field_tests report_tests scenario_tests daemon_tests)
    else
      targets=(all)
    fi
    ;;
  tsan)
    build=build-tsan sanitize=thread
    if [ "$ci" = --ci ]; then
      targets=(actor_tests runtime_tests)
    else
      targets=(actor_tests runtime_tests session_tests daemon_tests meander example_forecasts)
    fi
    ;;
  *) echo "usage: scripts/sanitize.sh asan|tsan [--ci]" >&2; exit 2 ;;
esac

cxx=()
if command -v clang++ >/dev/null 2>&1; then cxx=(-DCMAKE_CXX_COMPILER=clang++); fi
launcher=()
if [ "${SAN_CCACHE:-1}" = 1 ] && command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
build=${SAN_BUILD:-$build}
# shellcheck disable=SC2086
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMEANDER_SANITIZE=$sanitize "${cxx[@]}" "${launcher[@]}" \
  ${SAN_CMAKE_ARGS:-} >/dev/null
for t in "${targets[@]}"; do
  nice -n "$NICE" cmake --build "$build" -j "$JOBS" --target "$t"
done

# Every report fails its test: UBSan does not recover (-fno-sanitize-recover=all), ASan and TSan
# halt on the first error, LeakSanitizer runs at exit.
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$SRC/tests/sanitizers/tsan_suppressions.txt"

tests=()
if [ "${targets[0]}" != all ]; then
  regex=""
  for t in "${targets[@]}"; do
    [ "$t" = example_forecasts ] && continue
    [ "$t" = meander ] && regex="$regex|^daemon_(planar|geographic|check_config)\$" && continue
    regex="$regex|^$t\$"
  done
  tests=(-R "${regex#|}")
fi
cd "$build"
ctest --output-on-failure -j "$JOBS" "${tests[@]}"
