# Test scenario: the same pipeline on a small clipped region (about 21 x 22 km around San Juan),
# so that the end-to-end test is fast. Keys given here override config/config.yaml:
#   .venv/bin/snakemake --cores 2 --configfile config/test.yaml
# The region straddles longitude 66 W, so its field takes elevation both from an SRTM tile
# (east of 66 W) and from the contour interpolation (the missing tile N18W067, west of it).
run:
  name: San Juan test region

region:
  bbox: [-66.18, 18.30, -65.98, 18.50]

destinations: config/test/destinations.csv

# Small walk batches for every experiment, split in 3 shards per base, so that sharding is
# exercised.
walks:
  defaults: {walkers_per_base: 600, walkers_per_shard: 250}

# A small second batch and a short training for experience learning.
learning:
  train_routes: 60
  walkers_per_base: 600
  epochs: 4

# The planner stopped by an iteration limit, so that its plans are deterministic and quick.
planner:
  iteration_limit: 1000
  progress_s: [1, 2, 5]

# The campaign's planner stopped by an iteration limit too (per solve), so that its candidate
# sorties are deterministic and quick.
campaign:
  iteration_limit: 500

# The trade-off sweep's pools stopped by an iteration limit too, so that the sweep is
# deterministic (the cluster test compares it with the local run).
tradeoff:
  iteration_limit: 500
