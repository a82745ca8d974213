"""Export the planner's routes as GeoJSON (EPSG:4326), with a map of each base's routes beside
the walk's (zoomed to the base) and the set coverage against solver time."""

import logging

import geopandas as gpd
import pandas as pd

from dronego.data.field import read_field
from dronego.files import write_geojson
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.plots.planner import plot_plan_progress, plot_planner_routes
from dronego.routes.tables import best_routes, read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("export_planned_routes")
    inputs, output, params = snakemake.input, snakemake.output, snakemake.params
    field = read_field(inputs.field)
    plans = read_walks(inputs.plans, routes=True)
    # Every planned route (outcome "planned"), ranked by coverage within its base and problem.
    routes = best_routes(
        plans, field.grid, max(1, len(plans)), ("planned",), ("experiment", "base", "problem")
    )
    write_geojson(routes, output.geojson)
    experiment = params.experiment
    walk_best = gpd.read_file(inputs.walk_routes)
    walk_best = walk_best[walk_best["rank"] == 1]
    chosen = gpd.read_file(inputs.walk_chosen)
    distances = pd.read_parquet(inputs.walks, columns=["base", "walker", "distance_m"])
    walk_fleet = chosen[chosen["role"] == "fleet"].merge(
        distances, on=["base", "walker"], how="left", validate="many_to_one"
    )
    summary = pd.read_csv(inputs.summary)
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    drone = reconnaissance_drone(fleet)
    boxes = plot_planner_routes(
        field,
        routes,
        walk_best,
        walk_fleet,
        pd.read_csv(inputs.bases),
        output.figure,
        summary=summary,
        experiment=experiment,
        drone=drone,
        title=f"{params.name}: planned vs walk routes",
    )
    for base, (xmin, ymin, xmax, ymax) in zip(sorted(routes["base"].unique()), boxes, strict=True):
        log.info(
            "base %d: map zoomed to %.1f x %.1f km", base, (xmax - xmin) / 1e3, (ymax - ymin) / 1e3
        )
    progress = pd.concat([pd.read_csv(p) for p in inputs.progress], ignore_index=True)
    plot_plan_progress(
        progress,
        output.progress,
        summary=summary,
        title=f"{params.name}: planner set coverage against solver time",
    )


main(snakemake)
