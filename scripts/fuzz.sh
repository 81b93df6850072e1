#!/usr/bin/env bash
# Long fuzz runs of every mesh reader: scripts/fuzz.sh [seconds per fuzzer, default 60]
# Builds tests/fuzz on its own with clang (build-fuzz/), makes a seed corpus from small valid
# files, runs each libFuzzer target and prints its executions. Crashes land in build-fuzz/artifacts/.
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SOMA_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${SOMA_FUZZ_JOBS:-2}

if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz.sh: needs clang and libFuzzer: apt-get install -y clang libclang-rt-14-dev" >&2
  exit 2
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CXX=clang++ cmake -S "$root/tests/fuzz" -B "$build" -G Ninja -DSOMA_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$jobs"

work=$build/work
"$build/fuzz_make_seeds" "$work"
mkdir -p "$build/artifacts"
status=0
for format in ply obj off stl xyz; do
  log=$build/fuzz_$format.log
  echo "== fuzz_$format for ${seconds}s"
  if ! "$build/fuzz_$format" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -malloc_limit_mb=256 -max_len=8192 -print_final_stats=1 -dict="$work/$format.dict" \
        -artifact_prefix="$build/artifacts/$format-" "$work/corpus/$format" "$work/seeds/$format" \
        >"$log" 2>&1; then
    status=1
    echo "fuzz_$format FOUND A PROBLEM; see $log and $build/artifacts/" >&2
    grep -E 'ERROR|invariant|SUMMARY' "$log" | head -5 >&2 || true
  fi
  grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' "$log" || true
  echo "corpus: $(ls "$work/corpus/$format" | wc -l) inputs"
done
exit $status
