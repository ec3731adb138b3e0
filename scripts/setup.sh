#!/usr/bin/env bash
# Installs the Debian packages Meander builds against, when any is missing. Idempotent: on a
# machine that has them all it only checks. Needs root or sudo for the install itself.
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev        # Eigen 3.4: linear algebra in the domain
  libyaml-cpp-dev      # yaml-cpp 0.7: mission files
  catch2               # Catch2 2.13: tests
  nlohmann-json3-dev   # JSON output (route.json)
  libcli11-dev         # command line
  libcaf-dev           # CAF 0.17.6: actor runtime
  libnetcdf-dev netcdf-bin  # netCDF-C 4.9: forecast files
  libgeographiclib-dev # geodesy for real missions
  python3-netcdf4      # tests: an independent writer of forecast files (tests/data/)
)
# `setup.sh --hardening` (make sanitize, tsan, fuzz): clang and its sanitizer and libFuzzer
# runtimes, in place of the list above (which `make` checks first anyway).
if [ "${1:-}" = --hardening ]; then
  packages=(
    clang                # clang++ 14: -fsanitize-ignorelist, libFuzzer
    libclang-rt-14-dev   # ASan, UBSan, TSan and libFuzzer runtimes for clang 14
  )
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "setup: not root and no sudo; install these packages first: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
