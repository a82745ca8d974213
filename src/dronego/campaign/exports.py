"""The campaign's outputs (docs/outputs.md, results/campaign/{source}/): the schedule with its
cumulative shares, the sorties as routes, GeoJSON records, KML placemarks and QGroundControl
plans."""

from __future__ import annotations

import os

import numpy as np
import pandas as pd

from dronego.campaign.schedule import SCHEDULE_COLUMNS
from dronego.export.missions import PLAN_FACTS, PlanBuilder, track_waypoints
from dronego.planner.tables import write_plans

#: Columns of results/campaign/{source}/schedule.csv.
TABLE_COLUMNS = [
    "source",
    *SCHEDULE_COLUMNS[:2],
    "drone_model",
    *SCHEDULE_COLUMNS[2:],
    "cum_share_reach",
    "cum_share_island",
    "method",
    "time_limit_s",
    "iteration_limit",
    "plan",
]


def share_at(curve: pd.DataFrame, scope: str, hours: np.ndarray) -> np.ndarray:
    """The filmed share of ``scope`` at each of ``hours`` (the curve's last point at or
    before it)."""
    points = curve[curve["scope"] == scope].sort_values("hours", kind="stable")
    at = np.searchsorted(points["hours"].to_numpy(), np.asarray(hours, float), side="right") - 1
    return points["share"].to_numpy()[np.maximum(at, 0)]


def plan_name(base: int, drone: int, sortie: int) -> str:
    """The QGroundControl plan file of a sortie."""
    return f"base_{int(base)}_drone_{int(drone)}_sortie_{int(sortie):02d}.plan"


def schedule_table(
    schedule: pd.DataFrame,
    curve: pd.DataFrame,
    source: str,
    drone_model: str,
    pools: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """The schedule as written (:data:`TABLE_COLUMNS`): each sortie with the shares of the
    road importance within reach of all bases (``cum_share_reach``) and of the island
    (``cum_share_island``) filmed once it has landed, and how its candidates were made:
    ``pools`` (the planner pools' tables: method, time_limit_s, iteration_limit per base) or
    ``walk`` for the walk's routes."""
    table = schedule.copy()
    table.insert(0, "source", source)
    table.insert(3, "drone_model", drone_model)
    table["cum_share_reach"] = share_at(curve, "all", table["landing_h"])
    table["cum_share_island"] = share_at(curve, "island", table["landing_h"])
    if pools is not None and len(pools):
        facts = pools.groupby("base")[["method", "time_limit_s", "iteration_limit"]].first()
        for column in facts.columns:
            table[column] = table["base"].map(facts[column])
    else:
        table["method"] = "walk"
        table["time_limit_s"] = np.nan
        table["iteration_limit"] = -1
    table["plan"] = [
        plan_name(b, d, s)
        for b, d, s in zip(table["base"], table["drone"], table["sortie"], strict=True)
    ]
    return table[TABLE_COLUMNS]


def write_campaign_routes(
    table: pd.DataFrame, routes: list[np.ndarray], path: str | os.PathLike[str]
) -> None:
    """The sorties with their routes (``route``: flat cells, base first and last, as the walk
    shards'), as Parquet."""
    write_plans(table, routes, path)


def campaign_records(
    builder: PlanBuilder,
    table: pd.DataFrame,
    routes: list[np.ndarray],
    speed_ms: float,
):
    """The flight plans of the campaign, built by ``builder`` and flown at ``speed_ms`` (m/s,
    the schedule's): QGroundControl plans by file name, a GeoDataFrame (EPSG:4326) of the
    sorties with the schedule's columns and a 3-D LineString of the track (lon, lat, altitude
    AMSL in m), the KML placemarks (name, description, waypoints) and the plans.csv table
    (plan, base, drone, sortie and :data:`~dronego.export.missions.PLAN_FACTS`)."""
    import geopandas as gpd
    from shapely.geometry import LineString

    height_m = builder.settings.height_m
    plans, records, placemarks, facts = {}, [], [], []
    for row, route in zip(table.to_dict("records"), routes, strict=True):
        name = row["plan"].removesuffix(".plan")
        plan, track, fact = builder.plan(name, route, speed_ms, 1000 * row["length_km"])
        plans[row["plan"]] = plan
        points = track_waypoints(track)
        placemarks.append(
            (
                name,
                f"{row['source']} campaign, base {row['base']}, drone {row['drone']} "
                f"({row['drone_model']}), sortie {row['sortie']}: take-off "
                f"{row['takeoff_h']:.2f} h, landing {row['landing_h']:.2f} h, "
                f"{row['length_km']:.2f} km, new coverage {row['new_coverage']:.1f}, "
                f"{height_m:g} m above ground at {speed_ms:.1f} m/s",
                points,
            )
        )
        records.append(
            {**row, "geometry": LineString([(lon, lat, alt) for lat, lon, alt in points])}
        )
        facts.append(
            {
                "plan": fact.pop("plan"),
                "base": row["base"],
                "drone": row["drone"],
                "sortie": row["sortie"],
                **fact,
            }
        )
    frame = gpd.GeoDataFrame(
        records, columns=[*table.columns, "geometry"], geometry="geometry", crs="EPSG:4326"
    )
    columns = ["plan", "base", "drone", "sortie", *PLAN_FACTS]
    return plans, frame, placemarks, pd.DataFrame(facts, columns=columns)
