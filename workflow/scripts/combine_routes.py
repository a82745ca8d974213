"""Best route pairs (by CCR and by union coverage) and fleet route sets per base."""

import logging

import geopandas as gpd
import numpy as np
import pandas as pd

from dronego.combine import combine_base_routes
from dronego.field import read_field
from dronego.files import atomic_path
from dronego.fleet import read_fleet
from dronego.logs import setup_logging
from dronego.walk.batch import max_flight_distance_m, read_walks, route_lines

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
    # Reconnaissance drones of the base: a drone row serving several roles ("delivery+
    # reconnaissance") counts for each role in equal parts.
    rows = fleet_table[fleet_table["base"] == base.base]
    recon = sum(
        r.count / (r.role.count("+") + 1) for r in rows.itertuples() if "reconnaissance" in r.role
    )
    n_routes = params.analysis["fleet_routes"] or max(1, round(recon))
    pairs, chosen, cells = combine_base_routes(
        mine, field, (base.row, base.col), mfd_m, params.analysis["top_routes"], n_routes
    )
    pairs.insert(0, "base", base.base)
    chosen.insert(0, "base", base.base)
    pair_tables.append(pairs)
    set_tables.append(chosen)
    for c in cells:
        island_cells.update(c.tolist())
    by_walker = mine.set_index("walker")
    for p in pairs.itertuples():
        for walker in (p.walker_a, p.walker_b):
            features.append(
                {
                    "base": base.base,
                    "role": f"{p.kind}_pair",
                    "walker": int(walker),
                    "coverage": float(by_walker.loc[walker, "coverage"]),
                    "geometry": route_lines(field.grid, by_walker.loc[walker, "route"]),
                }
            )
    for c in chosen.itertuples():
        features.append(
            {
                "base": base.base,
                "role": "fleet",
                "walker": int(c.walker),
                "coverage": c.coverage,
                "order": c.order,
                "geometry": route_lines(field.grid, by_walker.loc[c.walker, "route"]),
            }
        )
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
importance = field.importance.ravel()
island_total = float(importance[field.land.ravel() == 1].sum())
union = float(importance[np.fromiter(island_cells, dtype=np.int64)].sum()) if island_cells else 0.0
island = pd.DataFrame(
    [
        {
            "experiment": experiment,
            "bases": len(bases),
            "routes": int(sum(len(t) for t in set_tables)),
            "union_NC": union,
            "island_road_importance": island_total,
            "share": union / island_total if island_total else np.nan,
        }
    ]
)
log.info(
    "island: %d routes cover %.2f of %.2f road importance (%.4f)",
    island["routes"][0],
    union,
    island_total,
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
with atomic_path(snakemake.output.geojson) as tmp:
    routes.to_file(tmp, driver="GeoJSON")
