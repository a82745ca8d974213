"""No-fly zones (config ``field.no_fly``, docs/model.md section 11): polygons no drone may
enter, read from a GeoJSON or GeoPackage in any CRS."""

from __future__ import annotations

import os

import geopandas as gpd

from dronego.errors import InputDataError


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
