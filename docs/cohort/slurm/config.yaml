# A Snakemake 7 profile for a Slurm cluster: every subject a job of its own, submitted with sbatch.
#   soma cohort manifest.csv --engine snakemake --profile docs/cohort/slurm --threads 4 --jobs 50
# --jobs is how many subjects run at once (here: how many Slurm jobs are queued at a time).
# Adjust the partition, memory and time to your cluster; one subject of the file route needs
# about 2 GB and a few minutes on one core (docs/cohort.md).
cluster: "sbatch --parsable --job-name=soma-{wildcards.subject} --cpus-per-task={threads} --mem=4G --time=00:30:00 --output=slurm-{wildcards.subject}-%j.txt"
jobs: 50
latency-wait: 60
keep-going: true
rerun-incomplete: true
