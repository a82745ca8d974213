# Reproducible default run: the Puerto Rico defaults with the planner and the campaign's
# candidate sorties stopped by iteration limits instead of wall-clock time, so that every figure
# of the run is the same on any machine and at any load:
#   snakemake --cores 2 --configfile config/reproduce.yaml
# The walk, field, fleet, bases and learning stages are already deterministic (one seed). With an
# iteration limit the solver ignores the time limit (docs/model.md sections 9 and 10); the
# limits below are about the solver effort of the default time limits (60 s per base for the
# planner, 15 s per base for the campaign) on one free core, from the iterations that default
# runs record (`iterations` in results/plans/summary.csv and results/campaign/planner/pools.csv).
# Only the solver times (wall_s, the progress checkpoints) still vary.
planner:
  iteration_limit: 20000

campaign:
  iteration_limit: 5000
