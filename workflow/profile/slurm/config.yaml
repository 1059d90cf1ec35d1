# A Snakemake 7 profile for flexid batch on a SLURM cluster (docs/batch.md):
#   flexid batch DIR --out OUT --profile /usr/share/flexid/workflow/profile/slurm
# Each experiment is one sbatch job (the summary is made on the submitting machine). flexid, DIR and
# OUT must be on a file system the nodes share. Edit the partition, the limits and jobs to suit.
cluster: "sbatch --parsable --job-name=flexid-{rule}-{jobid} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=.snakemake/slurm-%j.log"
jobs: 100
default-resources:
  - mem_mb=4000
  - runtime=30
latency-wait: 60
max-jobs-per-second: 5
keep-going: true
rerun-incomplete: true
printshellcmds: true
