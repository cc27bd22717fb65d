#!/usr/bin/env bash
# vela's one entry point: sets up a fresh Debian machine, builds, and runs.
#   ./make.sh demo   compress a real clip, validate every ISA, print size, error and speed
#   ./make.sh test   build and run the whole test suite (what CI runs)
#   ./make.sh sanitize | fuzz | bench-smoke   the extra CI stages (see .ci/run)
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
JOBS=$(nproc 2>/dev/null || echo 2)

PACKAGES=(cmake make g++ clang libclang-rt-14-dev libxsimd-dev libgtest-dev libgmock-dev libbenchmark-dev)

install_missing_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "make.sh: installing missing Debian packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
}

# configure_and_build DIR [cmake args...]
configure_and_build() {
  local dir=$1
  shift
  local werror=OFF
  [ -n "${CI:-}" ] && werror=${VELA_WERROR:-ON}
  cmake -S "$ROOT" -B "$dir" -DVELA_WERROR=$werror "$@" >/dev/null
  cmake --build "$dir" -j "$JOBS"
}

data_dir() { echo "${VELA_DATA_DIR:-$ROOT/../shared/data}"; }

case "${1:-}" in
  demo)
    install_missing_packages
    configure_and_build build/release -DCMAKE_BUILD_TYPE=Release
    shift
    VELA_DATA_DIR=$(data_dir) ./build/release/vela demo "$@"
    ;;
  test)
    install_missing_packages
    configure_and_build build/release -DCMAKE_BUILD_TYPE=Release
    VELA_DATA_DIR=$(data_dir) ctest --test-dir build/release --output-on-failure -j "$JOBS"
    ;;
  sanitize)
    install_missing_packages
    # Warnings are errors in the Release build (./make.sh test); the instrumented builds
    # (sanitize, fuzz) only report them, since g++ 12 warns falsely inside libstdc++ under ASan.
    VELA_WERROR=OFF configure_and_build build/sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVELA_SANITIZE=ON \
      -DVELA_BUILD_BENCH=OFF
    VELA_DATA_DIR=$(data_dir) ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      ctest --test-dir build/sanitize --output-on-failure -j "$JOBS"
    ;;
  fuzz)
    install_missing_packages
    CXX=clang++ VELA_WERROR=OFF configure_and_build build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVELA_BUILD_FUZZ=ON \
      -DVELA_BUILD_TESTS=OFF -DVELA_BUILD_BENCH=OFF
    VELA_DATA_DIR=$(data_dir) "$ROOT/fuzz/run.sh" build/fuzz "${FUZZ_SECONDS:-60}"
    ;;
  bench-smoke)
    install_missing_packages
    configure_and_build build/release -DCMAKE_BUILD_TYPE=Release
    VELA_DATA_DIR=$(data_dir) ./build/release/bench/vela_bench --benchmark_min_time=0.001 >/dev/null
    echo "make.sh: benchmark smoke pass finished"
    ;;
  *)
    echo "usage: ./make.sh demo|test|sanitize|fuzz|bench-smoke" >&2
    exit 2
    ;;
esac
