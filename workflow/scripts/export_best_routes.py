"""Export the best feasible routes of an experiment as GeoJSON (EPSG:4326) with a figure."""

import logging

import pandas as pd

from dronego.data.field import read_field
from dronego.files import write_geojson
from dronego.logs import setup_logging
from dronego.plots.routes import plot_routes
from dronego.routes.tables import best_routes, read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    field = read_field(snakemake.input.field)
    walks = read_walks(snakemake.input.shards, routes=True)
    routes = best_routes(walks, field.grid, snakemake.params.best)
    logging.getLogger("export_best_routes").info(
        "%d feasible routes exported (%d bases); best coverage %.2f",
        len(routes),
        routes["base"].nunique(),
        routes["coverage"].max() if len(routes) else float("nan"),
    )
    write_geojson(routes, snakemake.output.geojson)
    experiment = snakemake.wildcards.experiment
    plot_routes(
        field,
        routes,
        pd.read_csv(snakemake.input.bases),
        snakemake.output.figure,
        title=f"{snakemake.params.name}: best feasible routes, experiment {experiment}",
    )


main(snakemake)
