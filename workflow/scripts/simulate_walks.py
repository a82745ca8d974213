"""Simulate one shard of walkers from one base (docs/model.md section 6)."""

import logging
import time

import numba
import numpy as np
import pandas as pd

from dronego.data.field import read_field
from dronego.fleet.reconnaissance import base_origin
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.walk.batch import experiment_walk_settings
from dronego.walk.engine import simulate, write_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("simulate_walks")
    inputs, params, wildcards = snakemake.input, snakemake.params, snakemake.wildcards
    numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    settings = experiment_walk_settings(params.settings, params.walks, fleet, wildcards.experiment)
    base = int(wildcards.base)
    origin = base_origin(pd.read_csv(inputs.bases), base)
    first, stop = params.walkers
    walkers = np.arange(first, stop, dtype=np.int64)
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
    write_walks(result, snakemake.output.shard, base=base, experiment=wildcards.experiment)


main(snakemake)
