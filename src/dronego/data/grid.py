"""The raster grid the drones walk on: projected CRS, square cells snapped to the cell size."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from affine import Affine
from pyproj import CRS, Transformer


@dataclass(frozen=True)
class Grid:
    """A north-up raster grid.

    ``transform`` maps (col, row) of a cell's corner to projected x, y in metres;
    ``height`` rows by ``width`` columns; ``crs`` is a PROJ or WKT string.
    """

    crs: str
    transform: Affine
    width: int
    height: int

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns)."""
        return (self.height, self.width)

    @property
    def cell_size(self) -> float:
        """Cell edge length in metres."""
        return float(self.transform.a)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) in metres."""
        xmin, ymax = self.transform.c, self.transform.f
        return (xmin, ymax - self.height * self.cell_size, xmin + self.width * self.cell_size, ymax)

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y (metres) of every cell centre, each of shape :attr:`shape`."""
        cols = np.arange(self.width) + 0.5
        rows = np.arange(self.height) + 0.5
        xs = self.transform.c + cols * self.cell_size
        ys = self.transform.f - rows * self.cell_size
        return np.meshgrid(xs, ys)

    def rowcol(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Row and column (integers, may be outside the grid) of the cells holding x, y (m)."""
        col = np.floor((np.asarray(x) - self.transform.c) / self.cell_size).astype(int)
        row = np.floor((self.transform.f - np.asarray(y)) / self.cell_size).astype(int)
        return row, col

    def contains(self, row: np.ndarray, col: np.ndarray) -> np.ndarray:
        """Whether (row, col) lies inside the grid."""
        row, col = np.asarray(row), np.asarray(col)
        return (row >= 0) & (row < self.height) & (col >= 0) & (col < self.width)

    def lonlat_to_xy(self, lon: np.ndarray, lat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project longitude/latitude (degrees, EPSG:4326) to grid x, y (m)."""
        to_grid = Transformer.from_crs("EPSG:4326", CRS.from_user_input(self.crs), always_xy=True)
        return to_grid.transform(np.asarray(lon, float), np.asarray(lat, float))


def grid_for_bounds(
    bounds: tuple[float, float, float, float], cell_size: float, margin: float, crs: str
) -> Grid:
    """Smallest grid of ``cell_size`` m cells, edges on multiples of the cell size, covering
    ``bounds`` (xmin, ymin, xmax, ymax in metres) widened by ``margin`` metres on every side."""
    if cell_size <= 0:
        raise ValueError(f"cell size must be positive, got {cell_size}")
    xmin, ymin, xmax, ymax = bounds
    x0 = math.floor((xmin - margin) / cell_size) * cell_size
    y0 = math.floor((ymin - margin) / cell_size) * cell_size
    x1 = math.ceil((xmax + margin) / cell_size) * cell_size
    y1 = math.ceil((ymax + margin) / cell_size) * cell_size
    width = round((x1 - x0) / cell_size)
    height = round((y1 - y0) / cell_size)
    transform = Affine(cell_size, 0.0, x0, 0.0, -cell_size, y1)
    return Grid(crs=crs, transform=transform, width=width, height=height)
