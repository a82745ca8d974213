"""Flight plans of each base's fleet routes: GeoJSON, KML, one QGroundControl .plan per
drone sortie and their table plans.csv. The routes' name is ``params.experiment`` when given
(the planner's rule, export_planned_missions, has no wildcard), else the wildcard
``experiment`` of the walk's rule."""

import logging
from pathlib import Path

import geopandas as gpd
import pandas as pd

from dronego.data.field import read_field
from dronego.data.no_fly import read_no_fly
from dronego.export.flight import MissionSettings
from dronego.export.missions import PLAN_FACTS, PlanBuilder, mission_plans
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
    no_fly = inputs.get("no_fly") or None
    builder = PlanBuilder(
        read_field(inputs.field),
        MissionSettings.from_config(snakemake.params.missions),
        read_no_fly(no_fly) if no_fly else None,
    )
    plans, rows, kml, table = mission_plans(
        builder,
        pd.read_csv(inputs.fleet_routes),
        read_walks(inputs.shards, routes=True).set_index(["base", "walker"]),
        drone,
        float(fleet.drones.loc[drone, "speed_kmh"]),
        experiment,
    )
    out = Path(snakemake.output[0])
    out.mkdir(parents=True, exist_ok=True)
    for name, plan in plans.items():
        write_json(out / name, plan)
    for fact in table:
        log.info(
            "%s: %d route cells, %d waypoints, %d items, %.2f km at %.1f m/s, lowest "
            "clearance %.1f m",
            fact["plan"].removesuffix(".plan"),
            fact["cells"],
            fact["waypoints"],
            fact["items"],
            fact["length_m"] / 1000,
            fact["speed_ms"],
            fact["min_clearance_m"],
        )
    with atomic_path(out / "plans.csv") as tmp:
        pd.DataFrame(table, columns=["plan", "base", "sortie", *PLAN_FACTS]).to_csv(
            tmp, index=False
        )
    write_geojson(
        gpd.GeoDataFrame(rows, geometry="geometry", crs="EPSG:4326"), out / "routes.geojson"
    )
    with atomic_path(out / "routes.kml") as tmp:
        tmp.write_text(kml)


main(snakemake)
