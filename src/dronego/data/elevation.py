"""Elevation on the grid: DEM tile mosaic, contour interpolation and gap filling (metres)."""

from __future__ import annotations

import logging
import os
import zipfile
from collections.abc import Sequence
from pathlib import Path

import geopandas as gpd
import numpy as np
import rasterio
import rasterio.features
import rasterio.fill
import rasterio.merge
import shapely
from rasterio.warp import Resampling, reproject, transform_bounds

from dronego.data.grid import Grid
from dronego.errors import InputDataError

log = logging.getLogger(__name__)

#: Codes of the elevation-source layer.
SOURCE_NONE, SOURCE_DEM, SOURCE_CONTOURS, SOURCE_NEIGHBOURS = 0, 1, 2, 3
SOURCE_NAMES = {
    SOURCE_NONE: "none",
    SOURCE_DEM: "dem_tile",
    SOURCE_CONTOURS: "contour_interpolation",
    SOURCE_NEIGHBOURS: "neighbour_fill",
}


def raster_path(path: str | os.PathLike[str]) -> str:
    """A path rasterio can open: zipped tiles (e.g. SRTM ``.hgt.zip``) go through ``/vsizip/``."""
    path = Path(path)
    if path.suffix.lower() != ".zip":
        return str(path)
    with zipfile.ZipFile(path) as archive:
        members = [
            n for n in archive.namelist() if n.lower().endswith((".hgt", ".tif", ".tiff", ".img"))
        ]
    if not members:
        raise InputDataError(f"{path}: zip archive holds no .hgt or GeoTIFF raster")
    return f"/vsizip/{path.resolve()}/{members[0]}"


def mosaic_to_grid(tiles: Sequence[str | os.PathLike[str]], grid: Grid) -> np.ndarray:
    """Mosaic the DEM tiles and resample them onto ``grid`` by averaging (metres, float32).

    Tile voids and nodata are ignored by the average; cells with no valid source
    pixel are NaN. Tiles that do not overlap the grid are skipped. Tiles may be in any
    CRS: those sharing one are mosaicked together; where several CRSs are given, the cells
    the first CRS's tiles leave NaN are taken from the next CRS's, in the order given.
    """
    out = np.full(grid.shape, np.nan, dtype=np.float32)
    datasets = []
    try:
        for tile in tiles:
            try:
                datasets.append(rasterio.open(raster_path(tile)))
            except rasterio.errors.RasterioIOError as exc:
                raise InputDataError(f"{tile}: not a readable elevation raster ({exc})") from exc
        groups: list[list] = []
        for dataset in datasets:
            same = [g for g in groups if g[0].crs == dataset.crs]
            if same:
                same[0].append(dataset)
            else:
                groups.append([dataset])
        for group in groups:
            part = _mosaic_one_crs(group, grid)
            missing = np.isnan(out)
            out[missing] = part[missing]
    finally:
        for d in datasets:
            d.close()
    return out


def _grid_window(grid: Grid, crs) -> tuple[float, float, float, float]:
    """The grid's bounds (west, south, east, north) in ``crs``, densified at the edges."""
    return transform_bounds(grid.crs, crs, *grid.bounds, densify_pts=21)


def _overlaps(bounds, window: Sequence[float]) -> bool:
    """Whether a dataset's ``bounds`` (left, bottom, right, top) overlap ``window`` (west,
    south, east, north), both in the dataset's CRS."""
    west, south, east, north = window
    return (
        bounds.left < east and bounds.right > west and bounds.bottom < north and bounds.top > south
    )


def footprint_mask(tiles: Sequence[str | os.PathLike[str]], grid: Grid) -> np.ndarray:
    """True on the cells of ``grid`` whose centre lies inside the footprint of at least one DEM
    tile: its bounds in its own CRS, densified (64 vertices a side) and projected to the grid
    CRS, whatever nodata it holds inside. False on the cells outside every tile (uncovered:
    e.g. the open sea, for which no tile is published). Tiles whose bounds miss the grid's
    are skipped."""
    footprints = []
    for tile in tiles:
        with rasterio.open(raster_path(tile)) as dataset:
            crs, bounds = dataset.crs, dataset.bounds
        if not _overlaps(bounds, _grid_window(grid, crs)):
            continue
        step = max(bounds.right - bounds.left, bounds.top - bounds.bottom) / 64
        footprint = gpd.GeoSeries([shapely.box(*bounds)], crs=crs).segmentize(step)
        footprints.append(footprint.to_crs(grid.crs).iloc[0])
    if not footprints:
        return np.zeros(grid.shape, dtype=bool)
    return rasterio.features.geometry_mask(
        footprints, out_shape=grid.shape, transform=grid.transform, invert=True
    )


def _mosaic_one_crs(datasets: Sequence, grid: Grid) -> np.ndarray:
    """:func:`mosaic_to_grid` of open datasets that share one CRS."""
    out = np.full(grid.shape, np.nan, dtype=np.float32)
    crs = datasets[0].crs
    window = _grid_window(grid, crs)
    west, south, east, north = window
    pad = 2 * max(abs(datasets[0].res[0]), abs(datasets[0].res[1]))
    overlapping = [d for d in datasets if _overlaps(d.bounds, window)]
    if not overlapping:
        log.warning("no elevation tile overlaps the grid")
        return out
    log.info("mosaicking %d of %d elevation tiles", len(overlapping), len(datasets))
    nodata = overlapping[0].nodata if overlapping[0].nodata is not None else -32768
    mosaic, mosaic_transform = rasterio.merge.merge(
        overlapping,
        bounds=(west - pad, south - pad, east + pad, north + pad),
        nodata=nodata,
        dtype="float32",
    )
    source = mosaic[0].astype(np.float32)
    source[source == nodata] = np.nan
    reproject(
        source,
        out,
        src_transform=mosaic_transform,
        src_crs=crs,
        src_nodata=np.nan,
        dst_transform=grid.transform,
        dst_crs=grid.crs,
        dst_nodata=np.nan,
        resampling=Resampling.average,
    )
    return out


def contour_points(
    contours: gpd.GeoDataFrame, attribute: str, coast: shapely.Geometry | None, spacing: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample points (x, y in the layer's CRS) and elevations (m) along contour lines.

    Lines are densified to at most ``spacing`` metres between vertices; the
    coastline, when given, adds points at 0 m.
    """
    if attribute not in contours.columns:
        raise InputDataError(
            f"contour layer has no elevation attribute {attribute!r} "
            f"(columns: {[c for c in contours.columns if c != 'geometry']})"
        )
    geoms = shapely.segmentize(contours.geometry.values, spacing)
    coords, index = shapely.get_coordinates(geoms, return_index=True)
    values = contours[attribute].to_numpy(float)[index]
    if coast is not None and not coast.is_empty:
        coast_xy = shapely.get_coordinates(shapely.segmentize(coast, spacing))
        coords = np.vstack([coords, coast_xy])
        values = np.concatenate([values, np.zeros(len(coast_xy))])
    return coords, values


def interpolate_points(points: np.ndarray, values: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Piecewise-linear interpolation (Delaunay) of scattered values at target points;
    targets outside the points' convex hull take the nearest point's value."""
    if len(points) < 3:
        raise InputDataError("too few contour points inside the grid to interpolate elevation")
    # here, not at the top: every job that reads the field imports this module
    from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

    result = LinearNDInterpolator(points, values)(targets)
    outside = np.isnan(result)
    if outside.any():
        result[outside] = NearestNDInterpolator(points, values)(targets[outside])
    return result


def fill_from_neighbours(
    values: np.ndarray, valid: np.ndarray, max_distance_cells: int
) -> np.ndarray:
    """Fill invalid cells by inverse-distance interpolation from surrounding valid cells
    (GDAL fillnodata), searching up to ``max_distance_cells`` cells away."""
    filled = rasterio.fill.fillnodata(
        np.where(valid, values, 0).astype(np.float32),
        mask=valid.astype(np.uint8),
        max_search_distance=max_distance_cells,
        smoothing_iterations=0,
    )
    return filled


def agreement(reference: np.ndarray, estimate: np.ndarray) -> dict[str, float]:
    """Bias (m), RMSE (m) and Pearson correlation of ``estimate`` against ``reference``."""
    if reference.size < 2:
        return {
            "cells": int(reference.size),
            "bias_m": float("nan"),
            "rmse_m": float("nan"),
            "correlation": float("nan"),
        }
    diff = estimate - reference
    return {
        "cells": int(reference.size),
        "bias_m": round(float(diff.mean()), 2),
        "rmse_m": round(float(np.sqrt((diff**2).mean())), 2),
        "correlation": round(float(np.corrcoef(reference, estimate)[0, 1]), 4),
    }
