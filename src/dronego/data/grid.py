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


#: The config value of ``field.crs`` that derives the grid's CRS from ``region.bbox``.
AUTO_CRS = "auto"


def auto_crs(bbox: tuple[float, float, float, float] | list[float]) -> str:
    """The equal-area CRS of ``field.crs: auto`` for ``bbox`` (west, south, east, north in
    degrees, EPSG:4326), as a PROJ string in metres on the WGS84 datum.

    Albers equal-area conic centred on the bbox (``lon_0`` and ``lat_0`` at its centre) with
    standard parallels at 1/6 and 5/6 of its latitude span (the usual rule, which keeps the
    scale error smallest over the span). Where those two parallels are (nearly) symmetric
    about the equator (their latitudes sum to less than 1 degree), the cone degenerates, so the
    CRS is the Lambert cylindrical equal-area projection true to scale at the equator,
    shifted so that the bbox's centre is at (0, 0). A bbox crossing the antimeridian (west >=
    east) is out of scope and raises ValueError.
    """
    west, south, east, north = (float(v) for v in bbox)
    if not (west < east and south < north):
        raise ValueError(
            f"bbox must be [west, south, east, north] with west < east and south < north "
            f"(one that crosses the antimeridian is not supported), got {list(bbox)}"
        )
    lon_0 = (west + east) / 2
    lat_0 = (south + north) / 2
    span = north - south
    lat_1, lat_2 = south + span / 6, south + 5 * span / 6
    tail = "+x_0=0 +y_0={y_0} +datum=WGS84 +units=m +no_defs"
    if abs(lat_1 + lat_2) < 1.0:
        cea = f"+proj=cea +lon_0={lon_0:.6f} +lat_ts=0 "
        y_centre = Transformer.from_crs(
            "EPSG:4326", CRS.from_user_input(cea + tail.format(y_0=0)), always_xy=True
        ).transform(lon_0, lat_0)[1]
        return cea + tail.format(y_0=f"{-y_centre:.3f}")
    return (
        f"+proj=aea +lat_0={lat_0:.6f} +lon_0={lon_0:.6f} +lat_1={lat_1:.6f} +lat_2={lat_2:.6f} "
        + tail.format(y_0=0)
    )


def resolve_crs(crs: str, bbox: tuple[float, float, float, float] | list[float]) -> str:
    """The grid CRS for the config's ``field.crs``: :func:`auto_crs` of ``bbox`` for
    ``auto``, else ``crs`` itself (a PROJ string or EPSG code)."""
    return auto_crs(bbox) if crs.strip().lower() == AUTO_CRS else crs
