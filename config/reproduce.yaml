# Reproducible default run: the Puerto Rico defaults with the planner and the campaign's
# candidate sorties stopped by iteration limits instead of wall-clock time, so that every figure
# of the run is the same on any machine and at any load:
#   make reproduce   (.venv/bin/snakemake --cores all --configfile config/reproduce.yaml
#                     --directory runs/reproduce, then python -m dronego.published)
# docs/results.md holds the figures of this run, generated from it. The walk, field, fleet, bases and learning stages
# are deterministic anyway (one seed). With an iteration limit the solver ignores the time limit
# (docs/model.md sections 9 and 10), so the time limits stay as they are. The limits are about
# the solver effort of the default time limits (60 s per base for the planner's two problems,
# 15 s per base for the campaign's joint solve) on one free core: default runs on 2 cores at a
# load average of about 8 (a quarter of a core per job, the benchmarks' cpu_time) made 2 158 to
# 10 952 iterations per planner problem and 425 to 3 389 per campaign solve (`iterations` in
# results/plans/{base}.parquet and results/campaign/planner/pool/{base}.parquet).
# Only the solver times (wall_s, the progress checkpoints) still vary.
# The campaign runs 72 h from campaign.start (three days of daylight windows) instead of the
# default 24 h, so that docs/model.md section 10 can say when the roads are filmed.
planner:
  iteration_limit: 20000

campaign:
  iteration_limit: 5000
  hours: 72

# The trade-offs' pools (docs/model.md section 14) likewise: per pool, as the campaign's.
tradeoff:
  iteration_limit: 5000
