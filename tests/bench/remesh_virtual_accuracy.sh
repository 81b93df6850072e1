#!/bin/sh
# Accuracy and time of the default job's remesh on the five virtual subjects of docs/remesh.md
# (manual, not in ctest): runs pipelines/anthropometry.yaml up to remesh.mesh with the subject
# set on the command line, scores the result against the subject's source surface with
# remesh_tool compare, and prints one line per subject: node times (s) and the figures of the
# issue-4 goals (measured-skin mean / p95 mm, volume error %, genus) and of the hole fill
# (filled mean / p95 mm, truth -> result mean / p95 mm).
#   tests/bench/remesh_virtual_accuracy.sh BUILD_DIR [--set ...]   e.g. --set remesh.point_spacing=0.005
# Scan and clean are cached in $WORK/cache across runs (their keys do not depend on remesh's
# parameters), so a second run with other remesh settings pays for remesh only.
set -eu
BUILD=${1:?usage: remesh_virtual_accuracy.sh BUILD_DIR [--set node.param=value ...]}
shift
WORK=${SOMA_BENCH_WORK:-${TMPDIR:-/tmp}/soma-remesh-virtual}
mkdir -p "$WORK"
# The default job's first three nodes, as they are in pipelines/anthropometry.yaml (the later
# nodes are not needed and may change their ports independently).
job="$WORK/remesh_job.yaml"
{ echo "pipeline: anthropometry"; grep -E '^(params:|nodes:|  (scan|clean|remesh):)' pipelines/anthropometry.yaml; echo "outputs: [remesh.mesh]"; } >"$job"
for subject in "female-obese arms-relaxed 7" "female-average standard 3" "male-obese arms-relaxed 5" "male-average arms-touching 11" \
    "female-average hands-joined 13"; do
    preset=${subject%% *}; rest=${subject#* }; pose=${rest%% *}; seed=${rest#* }
    results="$WORK/results-$preset-$pose"
    log="$WORK/$preset-$pose.log"
    "$BUILD/soma" run "$job" --cache "$WORK/cache" --results "$results" \
        --target remesh.mesh scan.truth --set scan.preset="$preset" scan.pose="$pose" scan.seed="$seed" "$@" >"$log" 2>&1 || {
        echo "$preset $pose $seed: failed: $(grep -m1 'error:' "$log")"
        continue
    }
    times=$(grep -E '^ +(scan|clean|remesh) +(computed|from)' "$log" | awk '{printf "%s %s ", $1, $(NF-1)}')
    figures=$("$BUILD/tests/bench/remesh_tool" compare "$results/anthropometry/remesh.mesh.ply" "$results/anthropometry/scan.truth.ply" |
        python3 -c 'import json,sys; a=json.load(sys.stdin); print("measured %.3f / %.3f mm, filled %.3f / %.3f mm, truth->result %.3f / %.3f mm, volume %+.2f%%, genus %s, triangles %s" % (a["measured_to_truth_mean_mm"], a["measured_to_truth_p95_mm"], a["filled_to_truth_mean_mm"], a["filled_to_truth_p95_mm"], a["truth_to_result_mean_mm"], a["truth_to_result_p95_mm"], a["volume_error_percent"], a["genus"], a["triangles"]))')
    echo "$preset $pose $seed: $times| $figures"
done
