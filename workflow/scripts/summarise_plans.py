"""Compare the planned routes of every base with the walk's (docs/model.md section 9)."""

import logging

import pandas as pd

from dronego.data.field import read_field
from dronego.files import atomic_path
from dronego.fleet.reconnaissance import max_flight_distance_m
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.planner.tables import compare_with_walk
from dronego.routes.tables import read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("summarise_plans")
    inputs = snakemake.input
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    summary, fleet_routes = compare_with_walk(
        read_walks(inputs.plans, routes=True),
        read_field(inputs.field),
        pd.read_csv(inputs.bases),
        pd.read_csv(inputs.walk_summary),
        pd.read_csv(inputs.walk_fleet_routes),
        max_flight_distance_m(snakemake.params.mfd_km, fleet),
        snakemake.params.experiment,
    )
    for r in summary.itertuples():
        log.info(
            "base %d %s (%d routes): planner %.1f, walk %.1f, ratio %.2f, bound %.1f, gap %.2f",
            r.base,
            r.problem,
            r.routes,
            r.coverage,
            r.walk_coverage,
            r.ratio,
            r.bound,
            r.gap,
        )
    with atomic_path(snakemake.output.summary) as tmp:
        summary.to_csv(tmp, index=False)
    with atomic_path(snakemake.output.fleet_routes) as tmp:
        fleet_routes.to_csv(tmp, index=False)


main(snakemake)
