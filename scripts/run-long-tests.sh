#!/usr/bin/env bash
# The long suite (ctest label long: tests over 30 s under ASan, docs/building.md), which CI leaves
# out but for its fixed sample (label long_sample). Run after scripts/run-tests.sh, or on a
# Release build for speed:  scripts/run-long-tests.sh [BUILD_DIR] [ctest options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build/asan}
[ $# -gt 0 ] && shift
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
ctest --test-dir "$build_dir" --output-on-failure --timeout 1200 -j"$(nproc)" -L '^long' "$@"
