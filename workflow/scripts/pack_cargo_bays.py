"""Exact cargo-bay packing decision for every (destination, drone) plan (docs/model.md
section 4)."""

import logging
import time

import pandas as pd

from dronego.data.destinations import read_destinations
from dronego.files import atomic_path, write_json
from dronego.fleet.cargo import cargo_bay_plans, undecided_plans, unserved_destinations
from dronego.fleet.loads import check_carriable, load_splits
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.plots.fleet import bay_packing_panels, plot_bay_packings


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("pack_cargo_bays")
    inputs = snakemake.input
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    destinations = read_destinations(inputs.destinations)
    start = time.perf_counter()
    plans, placements = cargo_bay_plans(destinations, fleet, pd.read_csv(inputs.ranges))
    log.info("decided %d plans in %.3f s", len(plans), time.perf_counter() - start)
    for r in undecided_plans(plans).itertuples():
        log.warning(
            "%s with drone %s (bay %s): %s; counted as not feasible",
            r.destination,
            r.drone,
            r.bay,
            r.reason,
        )
    for dest in unserved_destinations(plans):
        mine = plans[plans["destination"] == dest]
        log.warning(
            "no drone can serve %s: %s",
            dest,
            ", ".join(f"{r.drone} {r.outcome}" for r in mine.itertuples()),
        )
    start = time.perf_counter()
    splits = load_splits(destinations, fleet)
    check_carriable(splits, fleet, inputs.destinations)
    log.info(
        "best load splits of %d (destination, drone, sorties) in %.3f s, %d feasible",
        len(splits),
        time.perf_counter() - start,
        int(splits["feasible"].sum()),
    )
    with atomic_path(snakemake.output.splits) as tmp:
        splits.round(4).to_csv(tmp, index=False)
    with atomic_path(snakemake.output.plans) as tmp:
        plans.round(4).to_csv(tmp, index=False)
    write_json(snakemake.output.placements, placements)
    # The paper's figure: the two plans with the longest D(l) of each destination.
    plot_bay_packings(bay_packing_panels(plans, placements, ranks=2), snakemake.output.figure)


main(snakemake)
