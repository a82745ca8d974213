"""Exact cargo-bay packing decision for every (destination, drone) plan (MODEL.md section 4)."""

import logging
import time

import pandas as pd

from dronego.cargo import cargo_bay_plans, undecided_plans, unserved_destinations
from dronego.destinations import read_destinations
from dronego.files import atomic_path, write_json
from dronego.fleet import read_fleet
from dronego.logs import setup_logging
from dronego.plots_fleet import plot_bay_packings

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
with atomic_path(snakemake.output.plans) as tmp:
    plans.round(4).to_csv(tmp, index=False)
write_json(snakemake.output.placements, placements)
# The paper's figure: the two plans with the longest D(l) of each destination.
top = plans[plans["rank"] <= 2].sort_values(["destination", "rank"])
panels = [
    (r["destination"], f"{r['drone']} (rank {r['rank']})", placements[r["destination"]][r["drone"]])
    for _, r in top.iterrows()
]
plot_bay_packings(panels, snakemake.output.figure)
