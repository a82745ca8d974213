"""Retrieve raw inputs from the user's own files (``data.source: files``).

Roads come from an OpenStreetMap extract (``.osm.pbf``, ``.osm``), read with GDAL's OSM
driver through pyogrio (layer ``lines``) and filtered by ``data.highway_classes``, or from a
vector file (GeoPackage, GeoJSON, Shapefile) whose class is the attribute
``data.files.roads_attribute``. Elevation comes from one or more GeoTIFFs in any CRS, each
checked to open and to have a CRS; the share of the region's bbox they leave uncovered (the
open sea, say, of which Copernicus GLO-30 publishes no tile) is recorded and logged, not an
error: the field stage decides, a cell outside every DEM being sea unless it holds a road.
Land and contours come from any vector file. Every dataset lands in the same layout as the
mirror and download modes (``resources/data/<dataset>/``: roads and vector layers as one GeoPackage,
the DEMs copied as they are), so the field is built the same way; the provenance record
lists each input file's path, size (bytes) and sha256. No manifest and no licence is
assumed: the user's files are their own.

Every check runs before anything is written; every file is written atomically.
"""

from __future__ import annotations

import glob
import logging
import os
import re
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import geopandas as gpd
import numpy as np
from shapely.geometry import box

from dronego.data.osm import ROAD_COLUMNS
from dronego.errors import InputDataError
from dronego.files import atomic_path, sha256_file

log = logging.getLogger(__name__)

#: OpenStreetMap extracts, read with GDAL's OSM driver.
OSM_SUFFIXES = (".osm.pbf", ".osm")
#: Other vector files (roads, land, contours), read with geopandas (pyogrio).
VECTOR_SUFFIXES = (".gpkg", ".geojson", ".json", ".shp")
#: Elevation rasters.
DEM_SUFFIXES = (".tif", ".tiff")
#: Share of the bbox (0..1) that the DEMs may leave uncovered (edge pixels, rounding) before
#: :func:`copy_elevation_files` warns of it (an info line below).
COVERAGE_TOLERANCE = 0.01

_REF = re.compile(r'"ref"=>"([^"]*)"')


def _suffix(path: Path, allowed: Sequence[str], role: str) -> str:
    """The suffix of ``allowed`` that ``path`` ends with, else an error naming the file and
    the supported extensions."""
    name = path.name.lower()
    for suffix in allowed:
        if name.endswith(suffix):
            return suffix
    raise InputDataError(
        f"{path}: unsupported {role} file extension; data.files.{role} must be one of "
        f"{', '.join(allowed)}"
    )


def _existing(path: str | os.PathLike[str], role: str) -> Path:
    """``path`` as a Path, or an error naming it when it is not a file."""
    path = Path(path)
    if not path.is_file():
        raise InputDataError(
            f"{path}: file of data.files.{role} not found (paths are relative to the project root)"
        )
    return path


def file_record(path: str | os.PathLike[str], dest: str | os.PathLike[str]) -> dict[str, Any]:
    """Provenance of one input file: where it came from, where it went, its size (bytes) and
    sha256; ``dataset`` is its name and ``source`` its path, so that the report's data-sources
    table lists it on a row of its own."""
    src = Path(path)
    return {
        "origin": str(src.resolve()),
        "path": str(dest),
        "bytes": src.stat().st_size,
        "sha256": sha256_file(src),
        "dataset": src.name,
        "source": f"files: {src.resolve()}",
    }


def files_record(role: str, files: list[dict[str, Any]], **extra: Any) -> dict[str, Any]:
    """The provenance record of a dataset retrieved from the user's files."""
    from dronego.data.retrieve import now_utc

    return {
        "role": role,
        "mode": "files",
        "source": "files",
        "retrieved_at": now_utc(),
        **extra,
        "files": files,
    }


def read_vector(path: str | os.PathLike[str], role: str, **kwargs: Any) -> gpd.GeoDataFrame:
    """Read a vector file (any format geopandas reads), an error naming the file and the fix
    when it is corrupt, truncated or not vector data."""
    try:
        frame = gpd.read_file(path, **kwargs)
    except Exception as exc:  # pyogrio DataSourceError / FeatureError, fiona errors
        raise InputDataError(
            f"{path}: cannot read the {role} file ({exc}); is it corrupt or truncated? "
            "Download or export it again"
        ) from exc
    if frame.crs is None:
        raise InputDataError(
            f"{path}: the {role} file has no CRS; save it with one (e.g. EPSG:4326)"
        )
    return frame


# --------------------------------------------------------------------------- roads


def read_osm_roads(
    path: str | os.PathLike[str], bbox: Sequence[float] | None = None
) -> gpd.GeoDataFrame:
    """The ways tagged ``highway`` of an OpenStreetMap extract (``.osm.pbf`` or ``.osm``),
    inside ``bbox`` (lon/lat W, S, E, N) when given, with the columns of
    :data:`~dronego.data.osm.ROAD_COLUMNS` in EPSG:4326 (``osm_id`` as ``way/<id>``)."""
    kwargs: dict[str, Any] = {
        "layer": "lines",
        "columns": ["osm_id", "name", "highway", "other_tags"],
    }
    if bbox is not None:
        kwargs["bbox"] = tuple(bbox)
    lines = read_vector(path, "roads", **kwargs)
    lines = lines[lines["highway"].notna()].copy()
    lines["osm_id"] = "way/" + lines["osm_id"].astype(str)
    tags = lines["other_tags"].fillna("").astype(str)
    lines["ref"] = [m.group(1) if (m := _REF.search(t)) else None for t in tags]
    return gpd.GeoDataFrame(lines[list(ROAD_COLUMNS)].reset_index(drop=True), crs="EPSG:4326")


def read_vector_roads(
    path: str | os.PathLike[str], attribute: str, bbox: Sequence[float] | None = None
) -> gpd.GeoDataFrame:
    """The line features of a vector roads file (any CRS), their class taken from
    ``attribute`` (renamed ``highway``), inside ``bbox`` (lon/lat) when given, in EPSG:4326
    with the columns of :data:`~dronego.data.osm.ROAD_COLUMNS`."""
    kwargs: dict[str, Any] = {}
    if bbox is not None:
        kwargs["bbox"] = gpd.GeoSeries([box(*bbox)], crs="EPSG:4326")
    frame = read_vector(path, "roads", **kwargs)
    if attribute not in frame.columns:
        raise InputDataError(
            f"{path}: no attribute {attribute!r} (data.files.roads_attribute) holding the road "
            f"class; its attributes are {sorted(c for c in frame.columns if c != 'geometry')}"
        )
    frame = frame[frame.geometry.geom_type.isin(["LineString", "MultiLineString"])]
    frame = frame.rename(columns={attribute: "highway"}).to_crs("EPSG:4326")
    if "osm_id" not in frame.columns:
        frame["osm_id"] = frame.index.astype(str)
    for column in ("name", "ref"):
        if column not in frame.columns:
            frame[column] = None
    return gpd.GeoDataFrame(frame[list(ROAD_COLUMNS)].reset_index(drop=True), crs="EPSG:4326")


def read_roads_file(
    path: str | os.PathLike[str] | None,
    highway_classes: Sequence[str],
    attribute: str = "highway",
    bbox: Sequence[float] | None = None,
) -> gpd.GeoDataFrame:
    """The roads of ``highway_classes`` in the user's roads file (OSM extract or vector
    file, see the module's docstring), inside ``bbox`` (lon/lat) when given.

    Raises :class:`InputDataError` naming the file when it is missing, of an unsupported
    extension, unreadable, or holds no road of the configured classes (naming the classes
    it holds)."""
    if path is None:
        raise InputDataError("data.files.roads is not set (data.source is files)")
    path = _existing(path, "roads")
    suffix = _suffix(path, OSM_SUFFIXES + VECTOR_SUFFIXES, "roads")
    if suffix in OSM_SUFFIXES:
        roads = read_osm_roads(path, bbox)
    else:
        roads = read_vector_roads(path, attribute, bbox)
    kept = roads[roads["highway"].isin(list(highway_classes))].reset_index(drop=True)
    if kept.empty:
        found = roads["highway"].dropna().astype(str).value_counts()
        listing = ", ".join(f"{c} ({n})" for c, n in found.items()) or "none"
        raise InputDataError(
            f"{path}: no road of the configured classes {list(highway_classes)} "
            f"(data.highway_classes){' inside bbox ' + str(list(bbox)) if bbox else ''}; "
            f"the classes found are: {listing}. Add some of them to data.highway_classes "
            "(and field.importance), or check the region's bbox"
        )
    log.info("%s: %d road ways of classes %s", path, len(kept), sorted(kept["highway"].unique()))
    return kept


def copy_roads_file(
    path: str | os.PathLike[str],
    highway_classes: Sequence[str],
    dest: str | os.PathLike[str],
    attribute: str = "highway",
    bbox: Sequence[float] | None = None,
) -> dict[str, Any]:
    """Read the user's roads file (:func:`read_roads_file`), write the kept roads to the
    GeoPackage ``dest`` atomically and return the provenance record (the input file's path,
    size and sha256, and the classes kept)."""
    roads = read_roads_file(path, highway_classes, attribute, bbox)
    with atomic_path(dest) as tmp:
        roads.to_file(tmp, layer="roads", driver="GPKG")
    record = file_record(path, dest)
    return files_record(
        "roads",
        [record],
        query={"bbox": list(bbox) if bbox else None, "highway": list(highway_classes)},
    )


# --------------------------------------------------------------------------- elevation


def elevation_paths(spec: str | Sequence[str] | None) -> list[Path]:
    """The DEM files of ``data.files.elevation`` (a path, a glob, or a list of them), in the
    order given (each glob sorted), without repeats. An error when none is set, or when a
    path or glob matches no file."""
    if spec is None:
        raise InputDataError(
            "data.files.elevation is not set (data.source is files): give one or more GeoTIFFs"
        )
    items = [spec] if isinstance(spec, str) else list(spec)
    paths: list[Path] = []
    for item in items:
        matches = sorted(glob.glob(item)) if glob.has_magic(item) else [item]
        if not matches:
            raise InputDataError(f"{item}: no file matches this data.files.elevation glob")
        for match in matches:
            path = _existing(match, "elevation")
            if path not in paths:
                paths.append(path)
    return paths


def check_dem(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Open one DEM and return its CRS, bounds (in its CRS) and nodata; an error naming the
    file when it is of an unsupported extension, corrupt or truncated, or has no CRS."""
    import rasterio

    path = Path(path)
    _suffix(path, DEM_SUFFIXES, "elevation")
    try:
        with rasterio.open(path) as dem:
            if dem.crs is None:
                raise InputDataError(
                    f"{path}: the DEM has no CRS; assign one (e.g. gdal_edit.py -a_srs "
                    "EPSG:4326, or gdalwarp -t_srs) and run again"
                )
            # Read one decimated overview of the whole raster, so that a truncated file fails
            # here and not in the middle of the field.
            dem.read(1, out_shape=(min(dem.height, 64), min(dem.width, 64)))
            return {"crs": dem.crs, "bounds": tuple(dem.bounds), "nodata": dem.nodata}
    except InputDataError:
        raise
    except Exception as exc:  # RasterioIOError and GDAL read errors
        raise InputDataError(
            f"{path}: cannot read the DEM ({exc}); is it corrupt or truncated? Download or "
            "export it again"
        ) from exc


def uncovered_share(
    dems: Sequence[dict[str, Any]], bbox: Sequence[float], samples: int = 101
) -> float:
    """Share (0..1) of the lon/lat ``bbox`` that no DEM's footprint covers, measured on a
    ``samples`` x ``samples`` lattice of points (the DEMs' bounds from :func:`check_dem`)."""
    from pyproj import Transformer

    west, south, east, north = bbox
    lon, lat = np.meshgrid(np.linspace(west, east, samples), np.linspace(south, north, samples))
    covered = np.zeros(lon.shape, dtype=bool)
    for dem in dems:
        x, y = Transformer.from_crs("EPSG:4326", dem["crs"], always_xy=True).transform(lon, lat)
        left, bottom, right, top = dem["bounds"]
        covered |= (x >= left) & (x <= right) & (y >= bottom) & (y <= top)
    return float(1.0 - covered.mean())


def copy_elevation_files(
    spec: str | Sequence[str] | None,
    bbox: Sequence[float],
    folder: str | os.PathLike[str],
    tolerance: float = COVERAGE_TOLERANCE,
    contours: bool = False,
) -> dict[str, Any]:
    """Check the DEMs of ``data.files.elevation`` (:func:`elevation_paths`,
    :func:`check_dem`), measure the share of ``bbox`` (lon/lat) that they leave uncovered
    (:func:`uncovered_share`), then copy each into ``folder`` (atomically, keeping its name)
    and return the provenance record, with that share as ``uncovered_share``.

    The uncovered share is not an error: it is logged (a warning above ``tolerance``, saying
    that the field stage decides: cells outside every DEM are sea unless they hold a road;
    with ``contours``, the contour layer fills those the land outline makes land). Nothing is
    copied when a check fails."""
    paths = elevation_paths(spec)
    dems = [check_dem(p) for p in paths]
    missing = uncovered_share(dems, bbox)
    files = []
    names: set[str] = set()
    for i, path in enumerate(paths):
        name = path.name if path.name not in names else f"{i:03d}_{path.name}"
        names.add(name)
        dest = Path(folder) / name
        with atomic_path(dest) as tmp:
            shutil.copyfile(path, tmp)
        files.append(file_record(path, dest))
    log.log(
        logging.WARNING if missing > tolerance else logging.INFO,
        "copied %d DEM file(s); they leave %.1f %% of the bbox %s uncovered: the field stage "
        "decides, cells outside every DEM are sea unless they hold a road (an error then: "
        "add the DEM tiles that cover them)%s",
        len(files),
        100 * missing,
        list(bbox),
        "; with a land outline, the contours fill the land among them" if contours else "",
    )
    return files_record("elevation_tile", files, uncovered_share=missing)


# --------------------------------------------------------------------------- other layers


def copy_layer_file(
    path: str | os.PathLike[str] | None, role: str, dest: str | os.PathLike[str]
) -> dict[str, Any]:
    """Read the user's vector layer (land outline or contours; any format and CRS), write it
    to the GeoPackage ``dest`` atomically (one file, whatever the input's sidecars) and
    return the provenance record."""
    if path is None:
        raise InputDataError(f"data.files.{role} is not set (data.source is files)")
    path = _existing(path, role)
    _suffix(path, VECTOR_SUFFIXES, role)
    frame = read_vector(path, role)
    if frame.empty:
        raise InputDataError(f"{path}: the {role} file holds no feature")
    with atomic_path(dest) as tmp:
        frame.to_file(tmp, layer=role, driver="GPKG")
    return files_record(role, [file_record(path, dest)])
