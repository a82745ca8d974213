"""A route's cells and its line (routes are flat cell indices, row * width + col)."""

from __future__ import annotations

import numpy as np
from pyproj import Transformer
from shapely.geometry import LineString

from dronego.data.grid import Grid


def route_cells(route: np.ndarray, width: int) -> np.ndarray:
    """Distinct flat cells a route visits or overflies (the middle cell of a two-cell move);
    ``width``: the grid's width in cells."""
    route = np.asarray(route, dtype=np.int64)
    rows, cols = np.divmod(route, width)
    jump = (np.abs(np.diff(rows)) == 2) | (np.abs(np.diff(cols)) == 2)
    middles = (route[:-1][jump] + route[1:][jump]) // 2
    return np.unique(np.concatenate([route, middles]))


def route_lines(grid: Grid, cells: np.ndarray) -> LineString:
    """LineString in EPSG:4326 through the centres of flat cell indices (row * width + col)."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), grid.width)
    t = grid.transform
    xs = t.c + (cols + 0.5) * t.a
    ys = t.f + (rows + 0.5) * t.e
    lon, lat = Transformer.from_crs(grid.crs, "EPSG:4326", always_xy=True).transform(xs, ys)
    return LineString(np.column_stack([lon, lat]))
