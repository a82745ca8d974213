"""Simulate one shard of walkers from one base (MODEL.md section 6)."""

import logging
import time

import numba
import numpy as np
import pandas as pd

from dronego.field import read_field
from dronego.fleet import read_fleet
from dronego.logs import setup_logging
from dronego.walk.batch import max_flight_distance_m, shard_walkers
from dronego.walk.engine import WalkSettings, simulate, write_walks

setup_logging(snakemake.log[0])
log = logging.getLogger("simulate_walks")
inputs, params, wildcards = snakemake.input, snakemake.params, snakemake.wildcards
numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
settings = WalkSettings.from_config(
    params.experiment,
    params.walks,
    max_flight_distance_m(params.walks, fleet),
    name=wildcards.experiment,
)
bases = pd.read_csv(inputs.bases).set_index("base")
base = int(wildcards.base)
origin = (int(bases.loc[base, "row"]), int(bases.loc[base, "col"]))
walkers = shard_walkers(
    int(wildcards.shard),
    params.experiment["walkers_per_base"],
    params.experiment["walkers_per_shard"],
)
field = read_field(inputs.field)
start = time.perf_counter()
result = simulate(field, origin, settings, walkers, params.seed, origin_name=f"base {base}")
elapsed = time.perf_counter() - start
table = result.table
log.info(
    "%d walkers (%d..%d) in %.2f s (including loading the compiled kernel): %s",
    len(walkers),
    walkers[0],
    walkers[-1],
    elapsed,
    table["outcome"].value_counts().to_dict(),
)
log.info(
    "moves %d, feasible share %.3f, mean coverage %.2f",
    int(table["moves"].sum()),
    float(np.mean(table["outcome"] == "home")),
    float(table["coverage"].mean()),
)
write_walks(result, snakemake.output[0], base=base, experiment=wildcards.experiment)
