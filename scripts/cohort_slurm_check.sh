#!/usr/bin/env bash
# The Slurm route of `soma cohort` on a one-node Slurm cluster started here (slurmctld and slurmd
# on this machine, munge for authentication): two virtual scans and a file that is no scan go
# through `soma cohort --engine snakemake --profile docs/cohort/slurm`, and the table must equal
# the local engine's byte for byte. Needs root (it starts the daemons, and stops them at the end)
# and the Debian packages slurm-wlm, munge and snakemake (scripts/setup.sh --tests installs them);
# without them it says so and exits 77 (a skip to ctest).
#   scripts/cohort_slurm_check.sh [--soma PATH] [--work DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
soma=$here/build/release/soma work=${TMPDIR:-/tmp}/soma-cohort-slurm
while [ $# -gt 0 ]; do
  case "$1" in
    --soma) soma=$(realpath "$2"); shift ;;
    --work) work=$2; shift ;;
    *) echo "cohort_slurm_check.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
[ "$(id -u)" = 0 ] || { echo "cohort_slurm_check.sh: skipped: needs root (it starts slurmctld, slurmd and munged)" >&2; exit 77; }
for p in slurm-wlm munge snakemake; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
    { echo "cohort_slurm_check.sh: skipped: package $p is not installed (scripts/setup.sh --tests)" >&2; exit 77; }
done
if pgrep -x slurmctld > /dev/null || pgrep -x slurmd > /dev/null; then
  echo "cohort_slurm_check.sh: skipped: a Slurm daemon already runs on this machine; this check starts its own" >&2; exit 77
fi
rm -rf "$work" && mkdir -p "$work/state" "$work/spool"

# munge: one key, the daemon run as root (--force) for this check only.
[ -s /etc/munge/munge.key ] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 2>/dev/null; chmod 400 /etc/munge/munge.key; }
mkdir -p /run/munge
munged --force --socket=/run/munge/munge.socket.2 --pid-file="$work/munged.pid"

host=$(hostname -s) cpus=$(nproc) memory=$(( $(free -m | awk '/^Mem:/ {print $2}') * 8 / 10 ))
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=soma-check
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
stop() {
  scontrol shutdown > /dev/null 2>&1 || true
  sleep 1
  for f in slurmd slurmctld munged; do [ -f "$work/$f.pid" ] && kill "$(cat "$work/$f.pid")" 2> /dev/null || true; done
}
trap stop EXIT
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 30); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 1; done
sinfo

for pair in m1:male-average f1:female-average; do
  "$soma" scan --preset "${pair#*:}" --seed 3 --resolution 300 --out "$work/${pair%%:*}" > /dev/null
done
echo "not a scan" > "$work/notes.txt"
printf 'subject,file,sex,weight [kg]\nm1,m1/scan.ply,m,72\nbad,notes.txt,,\nf1,f1/scan.ply,f,58\n' > "$work/manifest.csv"
cd "$work"
start=$(date +%s)
"$soma" cohort manifest.csv --engine snakemake --profile "$here/docs/cohort/slurm" --jobs 2 --threads 1 \
  --cache cache --out slurm --set voxel=0.01
echo "Slurm route: $(( $(date +%s) - start )) s; the jobs' Slurm logs: $(cd slurm && ls slurm-*.txt | tr '\n' ' ')"
[ "$(ls slurm/slurm-*.txt | wc -l)" = 3 ] || { echo "cohort_slurm_check: expected 3 Slurm jobs" >&2; exit 1; }
"$soma" cohort manifest.csv --jobs 2 --threads 1 --cache cache --out local --set voxel=0.01 --quiet
cmp slurm/cohort.csv local/cohort.csv
echo "cohort_slurm_check: the Slurm route's table equals the local one ($(wc -l < local/cohort.csv) lines)"
