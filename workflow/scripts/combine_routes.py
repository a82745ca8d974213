"""Best route pairs (by CCR and by union coverage) and fleet route sets per base."""

import logging

import geopandas as gpd
import pandas as pd

from dronego.combine import (
    chosen_route_features,
    combine_base_routes,
    island_coverage,
    reconnaissance_drones,
)
from dronego.field import read_field
from dronego.files import atomic_path, write_geojson
from dronego.fleet import read_fleet
from dronego.logs import setup_logging
from dronego.walk.batch import max_flight_distance_m, read_walks

setup_logging(snakemake.log[0])
log = logging.getLogger("combine_routes")
inputs, params = snakemake.input, snakemake.params
experiment = snakemake.wildcards.experiment
field = read_field(inputs.field)
fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
mfd_m = max_flight_distance_m(params.walks, fleet)
bases = pd.read_csv(inputs.bases)
fleet_table = pd.read_csv(inputs.fleet)
walks = read_walks(inputs.shards, routes=True)
pair_tables, set_tables, features, island_cells = [], [], [], set()
for base in bases.itertuples():
    mine = walks[walks["base"] == base.base]
    n_routes = params.analysis["fleet_routes"] or max(
        1, round(reconnaissance_drones(fleet_table, base.base))
    )
    pairs, chosen, cells = combine_base_routes(
        mine, field, (base.row, base.col), mfd_m, params.analysis["top_routes"], n_routes
    )
    features += chosen_route_features(mine, pairs, chosen, field.grid, base.base)
    pairs.insert(0, "base", base.base)
    chosen.insert(0, "base", base.base)
    pair_tables.append(pairs)
    set_tables.append(chosen)
    for c in cells:
        island_cells.update(c.tolist())
    for p in pairs.itertuples():
        log.info(
            "base %s %s: walkers %d + %d, NC %.2f, A %.2f, CCR %.3f, reach-normalised %.4f",
            base.base,
            p.kind,
            p.walker_a,
            p.walker_b,
            p.NC,
            p.A,
            p.CCR,
            p.reach_normalised,
        )
routes_count = int(sum(len(t) for t in set_tables))
island = pd.DataFrame(
    [
        {
            "experiment": experiment,
            "bases": len(bases),
            "routes": routes_count,
            **island_coverage(field, island_cells),
        }
    ]
)
log.info(
    "island: %d routes cover %.2f of %.2f road importance (%.4f)",
    routes_count,
    island["union_NC"][0],
    island["island_road_importance"][0],
    island["share"][0],
)
for name, table in (
    ("pairs", pd.concat(pair_tables, ignore_index=True)),
    ("fleet_routes", pd.concat(set_tables, ignore_index=True)),
    ("island", island),
):
    if "experiment" not in table:
        table.insert(0, "experiment", experiment)
    with atomic_path(snakemake.output[name]) as tmp:
        table.round(6).to_csv(tmp, index=False)
routes = gpd.GeoDataFrame(
    pd.DataFrame(features).assign(experiment=experiment), geometry="geometry", crs="EPSG:4326"
)
write_geojson(routes, snakemake.output.geojson)
