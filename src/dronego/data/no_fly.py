"""No-fly zones (config ``field.no_fly``, docs/model.md section 11): polygons no drone may
enter, read from a GeoJSON or GeoPackage in any CRS."""

from __future__ import annotations

import logging
import os
from typing import Any

import geopandas as gpd
import numpy as np
import rasterio.features
import shapely
import shapely.geometry

from dronego.data.grid import Grid
from dronego.errors import InputDataError

log = logging.getLogger(__name__)


def read_no_fly(path: str | os.PathLike[str]) -> gpd.GeoDataFrame:
    """The no-fly polygons of ``path`` in EPSG:4326, one row per polygon (multi-polygons are
    split), with a ``zone`` label (the file's ``name`` column when it has one, else the row
    number from 1). A file that cannot be read, has no CRS, or holds anything but polygons is
    an :class:`InputDataError` naming it."""
    try:
        frame = gpd.read_file(path)
    except Exception as error:  # any reader failure: name the file
        raise InputDataError(
            f"field.no_fly {path}: cannot read it as a vector file ({error})"
        ) from error
    if frame.empty:
        raise InputDataError(f"field.no_fly {path}: the file has no feature")
    if frame.crs is None:
        raise InputDataError(f"field.no_fly {path}: the file has no CRS")
    kinds = set(frame.geometry.geom_type.dropna())
    if frame.geometry.isna().any() or not kinds <= {"Polygon", "MultiPolygon"}:
        raise InputDataError(
            f"field.no_fly {path}: expected polygons only, found {sorted(kinds) or 'no geometry'}"
        )
    labels = frame["name"].astype(str) if "name" in frame.columns else None
    frame = gpd.GeoDataFrame(
        {"zone": labels if labels is not None else [str(i + 1) for i in range(len(frame))]},
        geometry=frame.geometry.to_crs("EPSG:4326").make_valid(),
        crs="EPSG:4326",
    ).explode(index_parts=False)
    frame = frame[frame.geometry.geom_type == "Polygon"].reset_index(drop=True)
    if frame.empty:
        raise InputDataError(f"field.no_fly {path}: no polygon of any area")
    return frame


def zone_masks(zones: gpd.GeoDataFrame, grid: Grid) -> list[np.ndarray]:
    """One boolean mask (the grid's shape) per zone of ``zones`` (any CRS), in their order:
    True on every cell the zone's polygon touches (rasterio ``all_touched``: a cell that the
    polygon's edge only crosses counts, not only the cells whose centre it covers)."""
    projected = zones.to_crs(grid.crs).geometry
    return [
        rasterio.features.rasterize(
            [(geometry, 1)],
            out_shape=grid.shape,
            transform=grid.transform,
            fill=0,
            dtype="uint8",
            all_touched=True,
        ).astype(bool)
        for geometry in projected
    ]


def rasterize_no_fly(zones: gpd.GeoDataFrame, grid: Grid) -> tuple[np.ndarray, list[dict]]:
    """The no-fly mask of ``zones`` (from :func:`read_no_fly`, any CRS) on ``grid``: 1 on
    every cell a zone touches (uint8), and per zone its label and number of cells. A zone
    wholly outside the grid (0 cells) is warned of by its label."""
    mask = np.zeros(grid.shape, dtype=np.uint8)
    counts = []
    for label, cells in zip(zones["zone"].astype(str), zone_masks(zones, grid), strict=True):
        n = int(cells.sum())
        if n == 0:
            log.warning(
                "no-fly zone %s lies wholly outside the field grid: it changes nothing", label
            )
        mask[cells] = 1
        counts.append({"zone": label, "cells": n})
    return mask, counts


def no_fly_summary(
    zones: list[dict], no_fly: np.ndarray, land: np.ndarray, importance: np.ndarray
) -> dict[str, Any]:
    """The field summary's ``no_fly`` block: the zones (label, cells touched), the cells a zone
    touches, and of those the land cells and road cells (importance > 0) taken out, with the
    road importance they carried (``land`` and ``importance`` as before the zones were
    applied) and its share of the field's road importance."""
    inside = no_fly == 1
    total = float(importance[land == 1].sum())
    taken = float(importance[inside & (land == 1)].sum())
    return {
        "zones": zones,
        "cells": int(inside.sum()),
        "land_cells": int((inside & (land == 1)).sum()),
        "road_cells": int((inside & (land == 1) & (importance > 0)).sum()),
        "road_importance": round(taken, 3),
        "road_importance_share": round(taken / total, 6) if total > 0 else 0.0,
    }


def mask_polygons(mask: np.ndarray, grid: Grid) -> list[shapely.Polygon]:
    """The outlines of the cells where ``mask`` is 1 (e.g. a field's no-fly band) as polygons
    in the grid's CRS (metres), edge-connected cells merged: what the maps draw."""
    cells = (np.asarray(mask) == 1).astype(np.uint8)
    if not cells.any():
        return []
    return [
        shapely.geometry.shape(geometry)
        for geometry, value in rasterio.features.shapes(
            cells, mask=cells.astype(bool), transform=grid.transform, connectivity=4
        )
        if value == 1
    ]
