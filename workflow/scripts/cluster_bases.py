"""Place the bases: weighted k-means over road points and destinations (MODEL.md section 5)."""

import logging

import geopandas as gpd
import pandas as pd

from dronego.bases import choose_bases
from dronego.destinations import locate_destinations, read_destinations
from dronego.field import read_field
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.plots_fleet import plot_bases

setup_logging(snakemake.log[0])
log = logging.getLogger("cluster_bases")
inputs, params = snakemake.input, snakemake.params
settings = params.bases
field = read_field(inputs.field)
destinations = locate_destinations(
    read_destinations(inputs.destinations), field.grid, field.land, source=inputs.destinations
)
plans = pd.read_csv(inputs.plans)
chosen, layouts, sample = choose_bases(
    field=field,
    destinations=destinations,
    plans=plans,
    range_model=params.range_model,
    k_max=settings["k_max"],
    road_points=settings["road_points"],
    destination_weight=settings["destination_weight"],
    weight_growth=settings["weight_growth"],
    max_reweights=settings["max_reweights"],
    seed=params.seed,
    n_init=settings["kmeans_n_init"],
)
if chosen.unreachable:
    log.warning(
        "k=%d leaves %s out of reach under the %s model",
        chosen.k,
        chosen.unreachable,
        params.range_model,
    )
assignment = chosen.assignment
bases = chosen.bases.assign(k=chosen.k)
per_base = assignment.groupby("base")
bases["destinations"] = bases["base"].map(per_base["destination"].agg(";".join)).fillna("")
for model in ("round_trip", "paper"):
    margins = per_base.apply(
        lambda g, m=model: ";".join(
            f"{d}:{v:.2f}" for d, v in zip(g["destination"], g[f"margin_{m}_km"], strict=True)
        )
    )
    bases[f"margins_{model}_km"] = bases["base"].map(margins).fillna("")
by_k = pd.DataFrame(
    [
        {
            "k": lay.k,
            "reweight_rounds": lay.rounds,
            "destination_weight": lay.destination_weight,
            "unreachable": ";".join(lay.unreachable),
            "n_unreachable": len(lay.unreachable),
            "bases": ";".join(f"({b.lat:.4f}, {b.lon:.4f})" for b in lay.bases.itertuples()),
            "chosen": lay.k == chosen.k,
        }
        for lay in layouts
    ]
)
columns = [
    "base",
    "lat",
    "lon",
    "x",
    "y",
    "k",
    "destinations",
    "margins_round_trip_km",
    "margins_paper_km",
    "row",
    "col",
    "centroid_x",
    "centroid_y",
    "snap_km",
]
for name, table in (("bases", bases[columns]), ("assignment", assignment), ("by_k", by_k)):
    with atomic_path(snakemake.output[name]) as tmp:
        table.round(4).to_csv(tmp, index=False)
points = gpd.GeoDataFrame(
    bases[columns], geometry=gpd.points_from_xy(bases["lon"], bases["lat"]), crs="EPSG:4326"
)
dest_layer = destinations.merge(assignment, left_on="id", right_on="destination", how="left")
dest_points = gpd.GeoDataFrame(
    dest_layer.drop(columns=["destination"]),
    geometry=gpd.points_from_xy(dest_layer["lon"], dest_layer["lat"]),
    crs="EPSG:4326",
)
with atomic_path(snakemake.output.gpkg) as tmp:
    points.to_file(tmp, layer="bases", driver="GPKG")
    dest_points.to_file(tmp, layer="destinations", driver="GPKG")
plot_bases(
    field,
    bases,
    destinations,
    assignment,
    sample,
    snakemake.output.figure,
    title=f"{params.name}: k = {chosen.k}",
)
log.info("k=%d bases at %s", chosen.k, by_k.loc[by_k["chosen"], "bases"].iloc[0])
