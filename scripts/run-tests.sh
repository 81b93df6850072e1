#!/usr/bin/env bash
# Quick start 2: install (with the reference tools the tests compare against), build the
# Debug + ASan/UBSan configuration with warnings as errors, run the whole test suite, then a
# short libFuzzer run of every mesh reader (scripts/fuzz.sh does long runs).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests --build-dir build/asan --build-type Debug --sanitize -DSOMA_WERROR=ON
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
# Every test but the long suite's (label long; its fixed sample, long_sample, runs here):
# scripts/run-long-tests.sh runs the rest.
ctest --test-dir build/asan --output-on-failure --timeout 1200 -j"$(nproc)" -LE '^long$' "$@"

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CXX=clang++ cmake -S tests/fuzz -B build/fuzz -G Ninja -DSOMA_FUZZ=ON -DSOMA_FUZZ_CI_SECONDS="${SOMA_FUZZ_CI_SECONDS:-5}" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null
cmake --build build/fuzz -j"$(nproc)"
ctest --test-dir build/fuzz --output-on-failure -L fuzz
