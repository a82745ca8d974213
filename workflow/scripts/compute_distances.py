"""Compute the client distances of one base (docs/model.md section 9, "Graph and distances"),
shared by its planned routes and its campaign sorties
(:func:`dronego.planner.run.run_distances`)."""

from dronego.fleet.reconnaissance import route_budget_m
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.planner.run import run_distances


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    run_distances(
        int(snakemake.wildcards.base),
        inputs.field,
        inputs.bases,
        route_budget_m(params.mfd_km, fleet, params.planner["reserve_share"]),
        float(params.planner["exact_radius_m"]),
        snakemake.output.distances,
    )


main(snakemake)
