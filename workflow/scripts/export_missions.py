"""Flight plans of each base's fleet routes: GeoJSON, KML and one QGroundControl .plan per
drone sortie. The routes' name is ``params.experiment`` when given (the planner's rule,
export_planned_missions, has no wildcard), else the wildcard ``experiment`` of the walk's rule."""

import logging
from pathlib import Path

import geopandas as gpd
import pandas as pd

from dronego.data.field import read_field
from dronego.export.missions import mission_plans
from dronego.files import atomic_path, write_geojson, write_json
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.routes.tables import read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("export_missions")
    inputs = snakemake.input
    experiment = snakemake.params.get("experiment") or snakemake.wildcards.experiment
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    drone = reconnaissance_drone(fleet)
    plans, rows, kml = mission_plans(
        read_field(inputs.field),
        pd.read_csv(inputs.fleet_routes),
        read_walks(inputs.shards, routes=True).set_index(["base", "walker"]),
        drone,
        float(fleet.drones.loc[drone, "speed_kmh"]) / 3.6,
        snakemake.params.height_m,
        experiment,
    )
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    for name, plan in plans.items():
        write_json(out / name, plan)
    for row in rows:
        log.info(
            "%s: %d waypoints, %.2f km",
            row["plan"].removesuffix(".plan"),
            row["waypoints"],
            row["distance_m"] / 1000,
        )
    write_geojson(
        gpd.GeoDataFrame(rows, geometry="geometry", crs="EPSG:4326"), out / "routes.geojson"
    )
    with atomic_path(out / "routes.kml") as tmp:
        tmp.write_text(kml)


main(snakemake)
