"""Experience learning for one base (docs/model.md section 7): train the network on the first
batch's best routes, walk the second batch without, with and with a control network."""

import logging

import numba
import pandas as pd

from dronego.analysis.learning import experience_batches, learning_settings
from dronego.data.field import read_field
from dronego.files import atomic_path
from dronego.fleet.reconnaissance import base_origin
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.routes.tables import read_walks
from dronego.walk.batch import experiment_walk_settings
from dronego.walk.engine import write_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("learn_experience")
    inputs, params, output = snakemake.input, snakemake.params, snakemake.output
    numba.set_num_threads(max(1, min(snakemake.threads, numba.config.NUMBA_NUM_THREADS)))
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    experiment = params.learning["experiment"]
    walk_settings = experiment_walk_settings(params.settings, params.walks, fleet, experiment)
    settings = learning_settings(params.learning)
    base = int(snakemake.wildcards.base)
    origin = base_origin(pd.read_csv(inputs.bases), base)
    field = read_field(inputs.field)
    first = read_walks(inputs.shards, routes=True)
    log.info("first batch: %d walkers of experiment %s", len(first), experiment)
    networks, history, second = experience_batches(
        field, origin, walk_settings, first, settings, params.seed, base, progress=log.info
    )
    for name, path in (("learned", output.network), ("control", output.control)):
        networks[name].save(path, base=base, mix=settings.mix, K=walk_settings.K)
    with atomic_path(output.training) as tmp:
        history.assign(base=base).to_csv(tmp, index=False)
    write_walks(second, output.walks, base=base, experiment=experiment)


main(snakemake)
