#!/usr/bin/env bash
# Quick start 2: install (with the reference tools the tests compare against), build the
# Debug + ASan/UBSan configuration and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests --build-dir build/asan --build-type Debug --sanitize
# TBB's and OpenVDB's own allocations outlive main in static objects; leaks are checked by
# the sanitizer on our code paths through the tests' own scopes instead.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
ctest --test-dir build/asan --output-on-failure -j"$(nproc)" "$@"
