"""Fill each base's container: drone boxes, then medical packages in the demand proportion."""

import logging
import time

import pandas as pd

from dronego.data.destinations import read_destinations
from dronego.files import atomic_path
from dronego.fleet.container import pack_base_containers
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.plots.fleet import container_panels, plot_containers


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("pack_containers")
    inputs = snakemake.input
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    start = time.perf_counter()
    summary, items, packings = pack_base_containers(
        pd.read_csv(inputs.fleet),
        pd.read_csv(inputs.assignment),
        read_destinations(inputs.destinations),
        fleet,
    )
    log.info("packed %d container(s) in %.2f s", len(packings), time.perf_counter() - start)
    for _, row in summary.iterrows():
        log.info(
            "base %d: fill ratio %.3f, %d supporting days (volume bound %d)",
            row["base"],
            row["fill_ratio"],
            row["supporting_days"],
            row["supporting_days_volume_bound"],
        )
    with atomic_path(snakemake.output.summary) as tmp:
        summary.to_csv(tmp, index=False)
    with atomic_path(snakemake.output.packed_items) as tmp:
        items.to_csv(tmp, index=False)
    plot_containers(container_panels(packings), snakemake.output.figure)


main(snakemake)
