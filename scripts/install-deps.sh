#!/usr/bin/env bash
# Installs every build and test dependency of nmpc-sim from Debian 12 packages.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev          # linear algebra (its AutoDiff module only in bench/bench_plant_kernels.cc)
  libyaml-cpp-dev        # scenario files
  coinor-libipopt-dev    # the NLP solver (with MUMPS)
  libcli11-dev           # command line
  libfmt-dev             # formatting
  catch2                 # unit tests
  nlohmann-json3-dev     # summary.json
  libboost-dev           # Boost.Odeint (adaptive Dormand-Prince)
  libbenchmark-dev       # benchmarks (Google Benchmark)
  python3-matplotlib     # scripts/plot.py: PNG plots of results
  python3-numpy          # scripts/plot.py
  clang-14 libclang-rt-14-dev  # scripts/fuzz.sh: libFuzzer + ASan/UBSan runtimes (clang++-14)
  clang-format-14 clang-tidy-14  # scripts/check_format.sh, scripts/check_tidy.sh (run-clang-tidy-14)
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
if [ -n "$SUDO" ] && ! command -v sudo >/dev/null 2>&1; then
  echo "install-deps: missing packages: ${missing[*]}" >&2
  echo "install-deps: not root and no sudo here: run 'bash scripts/setup.sh' as root (e.g. in the container's root shell)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
