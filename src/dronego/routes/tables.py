"""Reading route tables (walk shards, plans, pools) and exporting their best routes."""

from __future__ import annotations

import os
from collections.abc import Sequence

import geopandas as gpd
import pandas as pd
import pyarrow.parquet as pq

from dronego.data.grid import Grid
from dronego.routes.columns import BEST_ROUTE_COLUMNS, PLANNED_ROUTE_COLUMNS
from dronego.routes.geometry import route_lines


def read_walks(paths: Sequence[str | os.PathLike[str]], routes: bool = False) -> pd.DataFrame:
    """Concatenate route tables (walk shards, plans; without the route column unless
    ``routes``)."""
    frames = []
    for path in paths:
        columns = None if routes else [c for c in pq.read_schema(path).names if c != "route"]
        frames.append(pq.read_table(path, columns=columns).to_pandas())
    return pd.concat(frames, ignore_index=True)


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
    carry the walk columns plus :data:`~dronego.routes.columns.PLANNED_ROUTE_COLUMNS`; those
    present are kept, after :data:`~dronego.routes.columns.BEST_ROUTE_COLUMNS`). ``rank``
    counts from 1 within each ``by`` group."""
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
    columns = [*BEST_ROUTE_COLUMNS]
    columns += [c for c in PLANNED_ROUTE_COLUMNS if c in top.columns]
    return gpd.GeoDataFrame(top[columns].reset_index(drop=True), geometry=geometry, crs="EPSG:4326")
