# Cluster profile for SLURM (docs/cluster.md):
#   .venv/bin/snakemake --profile profiles/slurm
# The executor plugin (snakemake-executor-plugin-slurm) is in environment.lock. Every rule asks
# SLURM for its own resources: CPUs = the rule's threads, `mem_mb` and `runtime` (minutes)
# from the rule's `resources:` (workflow/rules/*.smk). The default-resources below only
# apply to a rule that declares none. The retrieve rules are local rules: they run here, on
# the submitting host, where the network is.
executor: slurm
jobs: 100
latency-wait: 60
printshellcmds: true
show-failed-logs: true
rerun-incomplete: true

# The keys a user sets for their cluster: the partition and the account that jobs are charged
# to (leave slurm_account out where the cluster has none). On the command line:
#   --default-resources slurm_partition=<partition> slurm_account=<account>
# Per rule, e.g. the planner on a partition of its own:
#   --set-resources plan_routes:slurm_partition=<partition>
default-resources:
  runtime: 30
  mem_mb: 2000
  # slurm_partition: <partition>
  # slurm_account: <account>

# Job status from squeue, which works with or without SLURM accounting (slurmdbd). Finished
# jobs stay visible to squeue for MinJobAge seconds (`scontrol show config | grep MinJobAge`),
# which must be at least 3 x slurm-init-seconds-before-status-checks (here 3 x 40 = 120 s; the
# SLURM default is 300 s). On a cluster with accounting the plugin falls back to sacct by itself
# when MinJobAge is shorter; there, `slurm-status-command: sacct` may also be set.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 40

# Small rules run together in group jobs, so that they do not each pay the start-up of a SLURM
# job: the queue, Snakemake starting inside the job, and the status checks that see it end.
# Connected jobs of one group go in one job. Each group here is a chain of jobs, each needing
# the one before (one "combine" job per experiment: combine_routes, then export_missions).
# A chain asks SLURM for the CPUs of its largest job, and the plugin runs a group's jobs one
# after another anyway (snakemake-executor-plugin-slurm issue #469). Jobs that could run side
# by side are left out of the groups: a group job asks for their sum but would still run them
# one by one, holding CPUs that idle. The exceptions are the report group (its last job
# waits for everything else; it also draws the drones' timelines), and the plans group, whose
# two exports of the planner's routes
# (export_planned_routes, export_planned_missions) both follow summarise_plans: with
# export_planned_missions a job of its own, Snakemake 9.27 once submitted the report group
# while it had not run (render_report reads its folder of plans), and the group failed
# waiting for it. The walk shards and the heavy rules (build_field, compute_distances,
# plan_routes, plan_sorties, learn_experience) stay jobs of their own, as do the trade-offs'
# mixes, k evaluations and sweep pools (each a job that the sweep spreads over the nodes);
# the trade-offs' table and its figures are a chain (summarise_tradeoffs, plot_tradeoffs). Submitting the shards as one SLURM
# array job (slurm-array-jobs: simulate_walks, plugin 2.8.0) was tried and not kept: each task
# still starts its own Snakemake, and the test config's cluster run took 329 s against 317 s
# without (one run each, load average 1.5; 4.0 against 3.7 s per Snakemake job beyond the
# local run), while the plugin names the tasks' logs where SLURM does not write them.
groups:
  compute_ranges: cargo
  pack_cargo_bays: cargo
  select_fleet: fleet
  pack_containers: fleet
  combine_routes: combine
  export_missions: combine
  summarise_plans: plans
  export_planned_routes: plans
  export_planned_missions: plans
  summarise_tradeoffs: tradeoffs
  plot_tradeoffs: tradeoffs
  compare_learning: report
  summarise_campaigns: report
  plot_timelines: report
  render_report: report

# `cores` caps the CPUs that one job asks for: a rule's threads are scaled down to it, and a
# group job stacks its jobs to fit in it. Keep it at the most threads a rule has (2:
# simulate_walks, learn_experience), and raise it with --set-threads.
cores: 2
