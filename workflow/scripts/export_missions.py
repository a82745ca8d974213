"""Flight plans of each base's fleet routes: GeoJSON, KML and one QGroundControl .plan per
drone sortie."""

import logging
from pathlib import Path

import geopandas as gpd
import pandas as pd
from shapely.geometry import LineString

from dronego.field import read_field
from dronego.files import atomic_path, write_geojson, write_json
from dronego.fleet import read_fleet, reconnaissance_drone
from dronego.logs import setup_logging
from dronego.missions import kml_document, qgc_plan, route_waypoints
from dronego.walk.batch import read_walks

setup_logging(snakemake.log[0])
log = logging.getLogger("export_missions")
inputs, experiment = snakemake.input, snakemake.wildcards.experiment
height = snakemake.params.height_m
field = read_field(inputs.field)
fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
drone = reconnaissance_drone(fleet)
speed_ms = float(fleet.drones.loc[drone, "speed_kmh"]) / 3.6
chosen = pd.read_csv(inputs.fleet_routes)
walks = read_walks(inputs.shards, routes=True).set_index(["base", "walker"])
out = Path(snakemake.output[0])
out.mkdir(parents=True, exist_ok=True)
rows, kml_routes = [], []
for r in chosen.itertuples():
    walk = walks.loc[(r.base, r.walker)]
    points = route_waypoints(field, walk["route"], height)
    name = f"base_{r.base}_sortie_{r.order}"
    write_json(out / f"{name}.plan", qgc_plan(points, height, speed_ms))
    description = (
        f"experiment {experiment}, base {r.base}, sortie {r.order}, walker {r.walker}, "
        f"drone {drone}, {walk['distance_m'] / 1000:.2f} km, coverage {r.coverage:.2f}, "
        f"{height:g} m above ground"
    )
    kml_routes.append((name, description, points))
    rows.append(
        {
            "experiment": experiment,
            "base": r.base,
            "sortie": r.order,
            "walker": r.walker,
            "drone": drone,
            "distance_m": float(walk["distance_m"]),
            "coverage": r.coverage,
            "waypoints": len(points),
            "height_m": height,
            "plan": f"{name}.plan",
            "geometry": LineString([(lon, lat, alt) for lat, lon, alt in points]),
        }
    )
    log.info("%s: %d waypoints, %.2f km", name, len(points), walk["distance_m"] / 1000)
table = gpd.GeoDataFrame(rows, geometry="geometry", crs="EPSG:4326")
write_geojson(table, out / "routes.geojson")
with atomic_path(out / "routes.kml") as tmp:
    tmp.write_text(kml_document(f"DroneGo {experiment} fleet routes", kml_routes))
