# Cluster profile for SLURM: `snakemake --profile profiles/slurm`.
# Needs the executor plugin, which is not in environment.lock:
#   .venv/bin/pip install snakemake-executor-plugin-slurm
executor: slurm
jobs: 100
latency-wait: 60
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true
default-resources:
  runtime: 60        # minutes per job
  mem_mb: 8000
  cpus_per_task: 1
