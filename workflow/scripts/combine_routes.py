"""Best route pairs (by CCR and by union coverage) and fleet route sets per base."""

import logging

import geopandas as gpd
import pandas as pd

from dronego.analysis.combine import combine_experiment_routes
from dronego.data.field import read_field
from dronego.files import atomic_path, write_geojson
from dronego.fleet.reconnaissance import max_flight_distance_m
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.routes.tables import read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("combine_routes")
    inputs, params = snakemake.input, snakemake.params
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    pairs, fleet_routes, island, features = combine_experiment_routes(
        read_walks(inputs.shards, routes=True),
        read_field(inputs.field),
        pd.read_csv(inputs.bases),
        pd.read_csv(inputs.fleet),
        max_flight_distance_m(params.mfd_km, fleet),
        params.top_routes,
        params.fleet_routes,
        snakemake.wildcards.experiment,
    )
    for p in pairs.itertuples():
        log.info(
            "base %s %s: walkers %d + %d, NC %.2f, A %.2f, CCR %.3f, reach-normalised %.4f",
            p.base,
            p.kind,
            p.walker_a,
            p.walker_b,
            p.NC,
            p.A,
            p.CCR,
            p.reach_normalised,
        )
    log.info(
        "island: %d routes cover %.2f of %.2f road importance (%.4f)",
        island["routes"][0],
        island["union_NC"][0],
        island["island_road_importance"][0],
        island["share"][0],
    )
    for name, table in (("pairs", pairs), ("fleet_routes", fleet_routes), ("island", island)):
        with atomic_path(snakemake.output[name]) as tmp:
            table.round(6).to_csv(tmp, index=False)
    write_geojson(
        gpd.GeoDataFrame(features, geometry="geometry", crs="EPSG:4326"), snakemake.output.geojson
    )


main(snakemake)
