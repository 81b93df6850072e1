#!/bin/sh
# Writes each subject's meshes and landmarks of a `soma validate` run to files, from the cache, so
# that pipelines/validate_replay.yaml can measure them again (e.g. after a change to measure.standard)
# without scanning and remeshing again:
#   scripts/validate_export.sh REPORT.md OUT_DIR [SOMA] [CACHE]
#   soma validate --pipeline pipelines/validate_replay.yaml --set dir=OUT_DIR
# REPORT.md is the run's report (its cohort table gives each subject's body, posture and seed).
set -eu
report=$1 out=$2 soma=${3:-soma} cache=${4:-${SOMA_CACHE:-.soma-cache}}
here=$(cd "$(dirname "$0")/.." && pwd)
grep -E '^\| s[0-9]+ \|' "$report" | while IFS='|' read -r _ id preset pose seed _; do
    id=$(echo $id) preset=$(echo $preset) pose=$(echo $pose) seed=$(echo $seed)
    "$soma" run "$here/pipelines/validate_subject.yaml" --quiet --cache "$cache" --results "$out/$id" \
        --set preset="$preset" --set pose="$pose" --set seed="$seed" \
        --target scan.truth --target scan.landmarks --target body.segments --target named.landmarks
    echo "$id exported"
done
