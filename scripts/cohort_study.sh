#!/usr/bin/env bash
# The cohort study (docs/studies/cohort.md): N virtual scan files written by `soma scan` (the
# export mode: presets first, then ANSUR II draws of alternating sex, postures cycled), through
# `soma cohort` with two subjects at once on a cold cache, then the first K again one at a time on
# another cold cache. Checks that the merged table holds each subject's own trunk.summary.csv
# values, to the bit, and prints the wall times as Markdown.
#   scripts/cohort_study.sh [--subjects 200] [--single 20] [--resolution 520] [--work DIR] [--soma PATH]
# A short run: scripts/cohort_study.sh --subjects 4 --single 2 --resolution 300
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
subjects=200 single=20 resolution=520 work=${TMPDIR:-/tmp}/soma-cohort-study soma=$here/build/release/soma
while [ $# -gt 0 ]; do
  case "$1" in
    --subjects) subjects=$2; shift ;;
    --single) single=$2; shift ;;
    --resolution) resolution=$2; shift ;;
    --work) work=$2; shift ;;
    --soma) soma=$2; shift ;;
    *) echo "cohort_study.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$work/scans"
presets=(female-thin female-average female-obese male-athletic male-average male-obese)
poses=(standard arms-relaxed legs-apart)
manifest=$work/manifest.csv
echo "subject,file,sex,preset,pose,seed,true_stature [m],true_waist [m],true_hip [m]" > "$manifest"
start=$(date +%s)
for i in $(seq 1 "$subjects"); do
  id=$(printf 's%03d' "$i")
  if [ "$i" -le ${#presets[@]} ]; then preset=${presets[$((i - 1))]}; elif [ $((i % 2)) = 1 ]; then preset=ansur-male; else preset=ansur-female; fi
  pose=${poses[$(((i - 1) % 3))]} seed=$((7000 + i))
  case $preset in female*|ansur-female) sex=f ;; *) sex=m ;; esac
  if [ ! -f "$work/scans/$id/truth.json" ]; then
    "$soma" scan --preset "$preset" --pose "$pose" --seed "$seed" --resolution "$resolution" --out "$work/scans/$id" > /dev/null
    rm -f "$work/scans/$id/truth.ply" # the source mesh: not needed here, and large
  fi
  truth=$(python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['measurements']; print(m['stature'], m['waist_girth'], m['hip_girth'], sep=',')" "$work/scans/$id/truth.json")
  echo "$id,scans/$id/scan.ply,$sex,$preset,$pose,$seed,$truth" >> "$manifest"
done
scan_s=$(( $(date +%s) - start ))
head -n $((single + 1)) "$manifest" > "$work/manifest_single.csv"

run_cohort() { # name manifest jobs
  rm -rf "$work/$1" "$work/cache_$1"
  local t0=$(date +%s.%N)
  "$soma" cohort "$2" --jobs "$3" --cache "$work/cache_$1" --out "$work/$1" --table trunk.summary --quiet > /dev/null
  echo "$(date +%s.%N) - $t0" | bc
}
wall2=$(run_cohort jobs2 "$manifest" 2)
cache_mb=$(du -sm "$work/cache_jobs2" | cut -f1)
rm -rf "$work/cache_jobs2"
wall1=$(run_cohort jobs1 "$work/manifest_single.csv" 1)
rm -rf "$work/cache_jobs1"

python3 - "$work" "$subjects" "$single" "$wall1" "$wall2" "$scan_s" "$resolution" "$cache_mb" <<'EOF'
import csv, json, math, sys
work, n, k, wall1, wall2, scan_s, resolution, cache_mb = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]), int(sys.argv[6]), sys.argv[7], sys.argv[8]
def table(path):
    rows = list(csv.reader(open(path)))
    return [dict(zip([h.split(' [')[0] for h in rows[0]], r)) for r in rows[1:]]
names = {'waist_girth': 'waist_circumference', 'hip_girth': 'hip_circumference'}
def check(run):
    merged, mismatches, compared = table(f'{work}/{run}/cohort.csv'), 0, 0
    for row in merged:
        if row['status'] != 'ok': continue
        own = table(f"{work}/{run}/subjects/{row['subject']}/anthropometry_file/trunk.summary.csv")[0]
        for col, value in own.items():
            if col == 'subject': continue
            compared += 1
            mismatches += row.get(names.get(col, col), row.get('trunk.summary.' + col)) != value
    return merged, compared, mismatches
def seconds(run, merged):
    return [json.load(open(f"{work}/{run}/subjects/{r['subject']}/subject.json"))['seconds'] for r in merged]
m2, c2, x2 = check('jobs2'); m1, c1, x1 = check('jobs1')
s2, s1 = seconds('jobs2', m2), seconds('jobs1', m1)
ok = [r for r in m2 if r['status'] == 'ok']
reliable = [r for r in ok if r.get('reliable') == '1']
err = [abs(float(r['stature']) - float(r['true_stature'])) * 1e3 for r in reliable if r['stature']]
med = lambda v: sorted(v)[len(v) // 2]
print(f"| | 2 subjects at once, 1 thread each | 1 subject at a time, 2 threads |")
print(f"|---|---|---|")
print(f"| subjects | {len(m2)} | {len(m1)} |")
print(f"| wall time | {wall2:.0f} s | {wall1:.0f} s |")
print(f"| wall time per subject | {wall2 / len(m2):.1f} s | {wall1 / len(m1):.1f} s |")
print(f"| one subject's run, median (min-max) | {med(s2):.1f} s ({min(s2):.1f}-{max(s2):.1f}) | {med(s1):.1f} s ({min(s1):.1f}-{max(s1):.1f}) |")
print(f"| merged cells compared with the subjects' own tables | {c2}, {x2} different | {c1}, {x1} different |")
print()
print(f"Scans: {n} files from `soma scan --resolution {resolution}` in {scan_s} s; cache after the {n}-subject run: {cache_mb} MB.")
print(f"Status: {len(ok)} ok, {len(m2) - len(ok)} failed; reliable = 1 on {len(reliable)}.")
for r in m2:
    if r['status'] != 'ok': print(f"- {r['subject']} ({r['preset']}, {r['pose']}): {r['error']}")
if err: print(f"Stature against the source's, reliable subjects: median |difference| {med(err):.1f} mm, max {max(err):.1f} mm.")
EOF
