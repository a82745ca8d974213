"""The tables and layers of placed bases (docs/model.md section 5): bases.csv, bases_by_k.csv,
the base-to-base distances and the GeoPackage layers (results/bases/)."""

from __future__ import annotations

import numpy as np
import pandas as pd

from dronego.fleet.bases import BaseLayout, geodesic_km
from dronego.fleet.tables import RANGE_MODELS


def shortfall_text(shortfalls_km: dict[str, float]) -> str:
    """``"CMC:4.34;T1:no plan"``: destinations with their shortfall (km; no plan when NaN)."""
    return ";".join(
        f"{d}:{s:.2f}" if np.isfinite(s) else f"{d}:no plan" for d, s in shortfalls_km.items()
    )


BASE_COLUMNS = (
    "base",
    "lat",
    "lon",
    "x",
    "y",
    "k",
    "delivery_drone",
    "worst_margin_km",
    "destinations",
    "margins_round_trip_km",
    "margins_paper_km",
    "tight_destinations",
    "unreachable_destinations",
    "row",
    "col",
    "centroid_x",
    "centroid_y",
    "snap_km",
)


def bases_table(layout: BaseLayout) -> pd.DataFrame:
    """bases.csv of a layout: one row per base with its delivery drone, the worst margin (km,
    the layout's range model) of that drone, per-destination margins of that drone under
    both models (``"HPS:0.07;PRCH:0.30"``, km), and its tight and unreachable destinations."""
    a = layout.assignment
    bases = layout.bases.assign(k=layout.k)

    def joined(rows: pd.DataFrame, value: str | None = None) -> pd.Series:
        text = {
            base: ";".join(
                str(r["destination"]) if value is None else f"{r['destination']}:{r[value]:.2f}"
                for _, r in group.iterrows()
            )
            for base, group in rows.groupby("base")
        }
        return bases["base"].map(lambda b: text.get(b, ""))

    bases["destinations"] = joined(a)
    for model in RANGE_MODELS:
        bases[f"margins_{model}_km"] = joined(a, f"margin_{model}_km")
    bases["tight_destinations"] = joined(a[a["tight"].astype(bool)])
    bases["unreachable_destinations"] = joined(a[a["destination"].isin(layout.unreachable)])
    return bases[list(BASE_COLUMNS)]


def layouts_table(layouts: list[BaseLayout], chosen: BaseLayout) -> pd.DataFrame:
    """bases_by_k.csv: per k tried, reweighting rounds, final destination weight, delivery
    drone per base (``"1:B;2:C"``), unreachable destinations, their number, total shortfall
    (km, finite ones), each shortfall (``"CMC:4.34"``), tight destinations and the bases."""
    return pd.DataFrame(
        [
            {
                "k": lay.k,
                "reweight_rounds": lay.rounds,
                "destination_weight": lay.destination_weight,
                "delivery_drones": ";".join(
                    f"{b.base}:{b.delivery_drone}" for b in lay.bases.itertuples()
                ),
                "unreachable": ";".join(lay.unreachable),
                "n_unreachable": len(lay.unreachable),
                "shortfall_km": lay.total_shortfall_km,
                "shortfalls": shortfall_text(lay.shortfalls_km),
                "tight": ";".join(lay.assignment.loc[lay.assignment["tight"], "destination"]),
                "bases": ";".join(f"({b.lat:.4f}, {b.lon:.4f})" for b in lay.bases.itertuples()),
                "chosen": lay.k == chosen.k,
            }
            for lay in layouts
        ]
    )


def base_distances(bases: pd.DataFrame) -> pd.DataFrame:
    """Geodesic distance (km) of every ordered pair of bases: from_base, to_base, distance_km."""
    rows = []
    for _, a in bases.iterrows():
        for _, b in bases.iterrows():
            if a["base"] != b["base"]:
                rows.append(
                    {
                        "from_base": a["base"],
                        "to_base": b["base"],
                        "distance_km": float(geodesic_km(a["lon"], a["lat"], b["lon"], b["lat"])),
                    }
                )
    return pd.DataFrame(rows, columns=["from_base", "to_base", "distance_km"])


def bases_layers(
    bases: pd.DataFrame, destinations: pd.DataFrame, assignment: pd.DataFrame
) -> tuple[object, object]:
    """The two EPSG:4326 point layers of ``results/bases/bases.gpkg``: the bases (the rows of
    :func:`bases_table`) and the destinations with their assignment (base, margins, status)."""
    import geopandas as gpd

    points = gpd.GeoDataFrame(
        bases, geometry=gpd.points_from_xy(bases["lon"], bases["lat"]), crs="EPSG:4326"
    )
    layer = destinations.merge(assignment, left_on="id", right_on="destination", how="left")
    dest_points = gpd.GeoDataFrame(
        layer.drop(columns=["destination"]),
        geometry=gpd.points_from_xy(layer["lon"], layer["lat"]),
        crs="EPSG:4326",
    )
    return points, dest_points
