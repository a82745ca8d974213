"""Batches of walks: shards, the max flight distance, summaries and route exports."""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence
from typing import Any

import geopandas as gpd
import numpy as np
import pandas as pd
import pyarrow.parquet as pq
from pyproj import Transformer
from shapely.geometry import LineString

from dronego.data.grid import Grid
from dronego.fleet.ranges import max_flight_distance_km
from dronego.fleet.selection import reconnaissance_drone
from dronego.fleet.tables import Fleet
from dronego.walk.engine import WalkSettings


def max_flight_distance_m(walks: Mapping[str, Any], fleet: Fleet) -> float:
    """MFD (m) of the walks: ``walks.mfd_km`` or, when null, the reconnaissance drone's MFD."""
    if walks.get("mfd_km") is not None:
        return float(walks["mfd_km"]) * 1000.0
    drone = fleet.drones.loc[reconnaissance_drone(fleet)]
    return float(max_flight_distance_km(drone["speed_kmh"], drone["flight_time_min"])) * 1000.0


def experiment_walk_settings(
    experiment: Mapping[str, Any], walks: Mapping[str, Any], fleet: Fleet, name: str
) -> WalkSettings:
    """The walk settings of one resolved experiment (``experiment``: model, alpha, beta, K,
    decay) with the shared ``walks`` keys, at the MFD of :func:`max_flight_distance_m`."""
    return WalkSettings.from_config(
        experiment, walks, max_flight_distance_m(walks, fleet), name=name
    )


def base_origin(bases: pd.DataFrame, base: int) -> tuple[int, int]:
    """(row, col) of ``base`` in a bases table (results/bases/bases.csv, column ``base``)."""
    row = bases.set_index("base").loc[base]
    return int(row["row"]), int(row["col"])


def read_walks(paths: Sequence[str | os.PathLike[str]], routes: bool = False) -> pd.DataFrame:
    """Concatenate shard tables (without the route column unless ``routes``)."""
    frames = []
    for path in paths:
        columns = None if routes else [c for c in pq.read_schema(path).names if c != "route"]
        frames.append(pq.read_table(path, columns=columns).to_pandas())
    return pd.concat(frames, ignore_index=True)


#: A feasible route with at most this many moves is trivial: it barely leaves the base
#: (docs/model.md section 8 reports their share beside the feasible share).
TRIVIAL_MOVES = 2


def summarise(walks: pd.DataFrame) -> pd.DataFrame:
    """Per experiment and base: walkers, the feasible (home) share of all walkers with a 95 %
    interval, outcome shares; of the feasible routes their number, the share that is trivial
    (at most :data:`TRIVIAL_MOVES` moves), median and mean distance (m), mean and best
    coverage; of all walkers (columns ending in ``_all``) mean moves, proposals, distance (m)
    and coverage."""
    rows = []
    for (experiment, base), group in walks.groupby(["experiment", "base"], observed=True):
        n = len(group)
        home = group["outcome"] == "home"
        share = home.mean()
        half = 1.96 * np.sqrt(share * (1 - share) / n)
        feasible = group[home]
        row = {
            "experiment": experiment,
            "base": base,
            "walkers": n,
            "feasible_share": share,
            "feasible_share_lo": max(0.0, share - half),
            "feasible_share_hi": min(1.0, share + half),
        }
        for outcome in ("home", "exhausted", "trapped", "stalled"):
            row[f"share_{outcome}"] = float((group["outcome"] == outcome).mean())
        some = len(feasible) > 0
        row.update(
            {
                "feasible_routes": len(feasible),
                "trivial_share_feasible": float((feasible["moves"] <= TRIVIAL_MOVES).mean())
                if some
                else np.nan,
                "median_distance_feasible_m": feasible["distance_m"].median() if some else np.nan,
                "mean_distance_feasible_m": feasible["distance_m"].mean() if some else np.nan,
                "mean_coverage_feasible": feasible["coverage"].mean() if some else np.nan,
                "best_coverage_feasible": feasible["coverage"].max() if some else np.nan,
                "mean_moves_all": group["moves"].mean(),
                "mean_proposals_all": group["proposals"].mean(),
                "mean_distance_all_m": group["distance_m"].mean(),
                "mean_coverage_all": group["coverage"].mean(),
            }
        )
        rows.append(row)
    return pd.DataFrame(rows)


def mfd_text(mfd_km: float | None) -> str:
    """The max flight distance in force, with its key: ``walks.mfd_km = 0.05 km`` or, when
    the key is null, the reconnaissance drone's MFD."""
    if mfd_km is None:
        return "walks.mfd_km null: the reconnaissance drone's MFD"
    return f"walks.mfd_km = {float(mfd_km):g} km"


def summary_log(summary: pd.DataFrame, mfd_km: float | None) -> list[tuple[int, str]]:
    """The log records of a :func:`summarise` table, one or two per experiment and base, as
    (logging level, text). A base with no feasible route gets its count (0) and a WARNING
    that names ``walks.mfd_km`` (``mfd_km``, km; None: null) and says what it means,
    instead of route figures: no NaN is printed."""
    records = []
    for row in summary.itertuples():
        head = (
            f"{row.experiment} base {row.base}: {row.walkers} walkers, "
            f"feasible share {row.feasible_share:.3f}"
        )
        if row.feasible_routes > 0:
            records.append(
                (
                    logging.INFO,
                    f"{head}; feasible routes: {100 * row.trivial_share_feasible:.1f} % trivial "
                    f"(<= {TRIVIAL_MOVES} moves), median distance "
                    f"{row.median_distance_feasible_m:.0f} m, mean coverage "
                    f"{row.mean_coverage_feasible:.2f}, best {row.best_coverage_feasible:.2f}",
                )
            )
            continue
        shares = ", ".join(
            f"{outcome} {100 * getattr(row, f'share_{outcome}'):.1f} %"
            for outcome in ("exhausted", "trapped", "stalled")
        )
        records.append((logging.INFO, f"{head}; 0 feasible routes"))
        records.append(
            (
                logging.WARNING,
                f"experiment {row.experiment}, base {row.base}: none of the {row.walkers} "
                f"walkers came back home within the max flight distance ({mfd_text(mfd_km)}); "
                f"outcomes: {shares}. The batch has no feasible route: the route columns of "
                "its summary (trivial share, distances, coverage of the feasible routes) are "
                "left empty and it has no best route. A max flight distance shorter than a "
                "round trip from the base does this; check walks.mfd_km, then the "
                f"experiment's walk settings (walks.experiments.{row.experiment}).",
            )
        )
    return records


def route_lines(grid: Grid, cells: np.ndarray) -> LineString:
    """LineString in EPSG:4326 through the centres of flat cell indices (row * width + col)."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), grid.width)
    t = grid.transform
    xs = t.c + (cols + 0.5) * t.a
    ys = t.f + (rows + 0.5) * t.e
    lon, lat = Transformer.from_crs(grid.crs, "EPSG:4326", always_xy=True).transform(xs, ys)
    return LineString(np.column_stack([lon, lat]))


#: The planner's own columns of a planned route (results/plans/{base}.parquet), carried by
#: :func:`best_routes` when present; walk shards have none of them.
PLANNED_ROUTE_COLUMNS = ("problem", "routes", "vehicle", "set_coverage", "bound", "gap")


def best_routes(
    walks: pd.DataFrame,
    grid: Grid,
    n: int,
    outcomes: Sequence[str] = ("home",),
    by: Sequence[str] = ("experiment", "base"),
) -> gpd.GeoDataFrame:
    """The ``n`` feasible routes of highest coverage per experiment and base (per ``by``), as
    EPSG:4326 LineStrings with their attributes. ``walks`` needs the route column.

    A route is feasible when its outcome is one of ``outcomes``: ``home`` for walks (a route
    that came back), ``planned`` for the planner's routes (results/plans/{base}.parquet, which
    carry the walk columns plus :data:`PLANNED_ROUTE_COLUMNS`; those present are kept, after
    the walk columns). ``rank`` counts from 1 within each ``by`` group."""
    by = list(by)
    feasible = walks[walks["outcome"].astype(str).isin(list(outcomes))]
    top = (
        feasible.sort_values(
            [*by, "coverage", "walker"], ascending=[True] * len(by) + [False, True]
        )
        .groupby(by, observed=True)
        .head(n)
        .copy()
    )
    top["rank"] = top.groupby(by, observed=True).cumcount() + 1
    geometry = [route_lines(grid, r) for r in top["route"]]
    top["cells"] = [len(r) for r in top["route"]]
    top["outcome"] = top["outcome"].astype(str)
    columns = [
        "experiment",
        "base",
        "rank",
        "walker",
        "alpha",
        "beta",
        "outcome",
        "moves",
        "proposals",
        "distance_m",
        "coverage",
        "cells",
    ]
    columns += [c for c in PLANNED_ROUTE_COLUMNS if c in top.columns]
    return gpd.GeoDataFrame(top[columns].reset_index(drop=True), geometry=geometry, crs="EPSG:4326")
