#!/usr/bin/env bash
# Builds vic and runs every test: a Release build (all tests), then a Debug build with
# AddressSanitizer + UndefinedBehaviorSanitizer (unit and C API tests; no CLI, no benchmarks). Installs what
# is missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export CCACHE_BASEDIR="$root"
bash tools/install-deps.sh

jobs=$(nproc)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

echo "== Release build and tests" >&2
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

echo "== Debug build with AddressSanitizer and UndefinedBehaviorSanitizer" >&2
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DVIC_SANITIZE=ON -DVIC_BUILD_BENCHMARKS=OFF -DVIC_BUILD_TOOLS=OFF \
  "${launcher[@]}" >/dev/null
cmake --build build-asan -j "$jobs"
# The real-data accuracy and Monte-Carlo tests (statistics over many full calibrations) run in the
# Release build only: their code paths are those of the smaller tests, and under the sanitizers they
# would take a third of the run.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE no-sanitizer \
  -E 'EurocAgreesWithThePublished|MonteCarloCovarianceIsConsistent|MonteCarloErrorsMatchTheReportedCovariance'
