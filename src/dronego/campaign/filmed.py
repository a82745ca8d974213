"""Cells already filmed before the campaign (``campaign.filmed``; docs/model.md section 10):
re-planning day two from the routes flown on day one.

A file of routes flown is the campaign's own sorties.geojson (3-D LineStrings, lon/lat/alt),
any LineString or MultiLineString file that geopandas reads (GeoJSON, GeoPackage; any CRS),
or a QGroundControl ``.plan`` (its take-off position and the lat/lon of its waypoint items);
a folder stands for the ``.plan`` files in it. Every field cell a line passes through counts
as filmed: every cell a straight piece of a line crosses (exactly, not sampled).
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import shapely
from pyproj import Transformer

from dronego.errors import InputDataError
from dronego.files import StrPath

if TYPE_CHECKING:  # the workflow imports this module in every job: no raster imports
    from dronego.data.field import Field

#: MAVLink mission commands whose params[4:6] are a position flown through: waypoint (16),
#: take-off (22) and land (21).
PLAN_POSITION_COMMANDS = (16, 21, 22)


def filmed_paths(filmed: StrPath | Sequence[StrPath] | None) -> list[Path]:
    """The files of ``campaign.filmed``: none for None, a folder's ``*.plan`` files (sorted),
    files as given. A path that does not exist is an InputDataError naming it."""
    if filmed is None:
        return []
    items = [filmed] if isinstance(filmed, str | Path) else list(filmed)
    paths: list[Path] = []
    for item in items:
        path = Path(item)
        if path.is_dir():
            plans = sorted(path.glob("*.plan"))
            if not plans:
                raise InputDataError(f"campaign.filmed: folder {path} holds no .plan file")
            paths.extend(plans)
        elif path.is_file():
            paths.append(path)
        else:
            raise InputDataError(f"campaign.filmed: {path} does not exist")
    return paths


def _plan_line(path: Path) -> list[shapely.LineString]:
    """The line a QGroundControl plan flies (lon/lat, EPSG:4326)."""
    try:
        plan = json.loads(path.read_text())
        mission = plan["mission"]
        points = []
        home = mission.get("plannedHomePosition")
        if home:
            points.append((float(home[1]), float(home[0])))
        for item in mission.get("items", []):
            if item.get("type") == "SimpleItem" and item.get("command") in PLAN_POSITION_COMMANDS:
                lat, lon = item["params"][4], item["params"][5]
                if lat is not None and lon is not None and (lat, lon) != (0, 0):
                    points.append((float(lon), float(lat)))
    except (ValueError, KeyError, TypeError, IndexError) as error:
        raise InputDataError(f"campaign.filmed: {path} is not a QGroundControl plan") from error
    if len(points) < 2:
        raise InputDataError(f"campaign.filmed: {path} has no line to fly (fewer than 2 points)")
    return [shapely.LineString(points)]


def read_flown_lines(path: StrPath) -> tuple[list[shapely.Geometry], str]:
    """The lines of one file of routes flown (2-D) and their CRS: a ``.plan`` file's in
    EPSG:4326, another file's LineStrings and MultiLineStrings in the file's CRS. A file
    without line geometry is an InputDataError naming it."""
    path = Path(path)
    if path.suffix.lower() == ".plan":
        return _plan_line(path), "EPSG:4326"
    import geopandas as gpd

    try:
        frame = gpd.read_file(path)
    except Exception as error:  # any reader failure: a bad input file
        raise InputDataError(f"campaign.filmed: cannot read {path}: {error}") from error
    geometry = frame.geometry[frame.geometry.notna()]
    lines = [
        shapely.force_2d(g)
        for g in geometry
        if g.geom_type in ("LineString", "MultiLineString") and not g.is_empty
    ]
    if not lines:
        types = sorted(set(geometry.geom_type)) or ["none"]
        raise InputDataError(
            f"campaign.filmed: {path} has no line geometry (LineString or MultiLineString; "
            f"found {', '.join(types)})"
        )
    return lines, str(frame.crs or "EPSG:4326")


def segment_cells(start: np.ndarray, end: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of every cell the straight segment from ``start`` to ``end`` (column, row
    in grid units, floats) runs through for a positive length, in order: cut where it crosses
    each column and row line, one cell per piece between cuts (a corner touch is no piece)."""
    (x0, y0), (x1, y1) = start, end
    cuts = [np.array([0.0, 1.0])]
    for a, b in ((x0, x1), (y0, y1)):
        if b != a:
            lines = np.arange(np.floor(min(a, b)) + 1.0, np.ceil(max(a, b)))
            cuts.append((lines - a) / (b - a))
    ts = np.unique(np.clip(np.concatenate(cuts), 0.0, 1.0))
    pieces = np.diff(ts) > 1e-9
    middle = 0.5 * (ts[:-1] + ts[1:])[pieces]
    if not len(middle):  # a point: its own cell
        middle = np.array([0.0])
    cols = np.floor(x0 + middle * (x1 - x0)).astype(np.int64)
    rows = np.floor(y0 + middle * (y1 - y0)).astype(np.int64)
    return rows, cols


def line_cells(field: Field, lines: Sequence[shapely.Geometry], crs: str) -> np.ndarray:
    """The distinct flat field cells the ``lines`` (in ``crs``) pass through: every cell a
    straight piece of a line crosses for a positive length (exact, not sampled); cells outside
    the grid are dropped."""
    grid = field.grid
    transform = Transformer.from_crs(crs, grid.crs, always_xy=True)
    t = grid.transform
    cells = []
    for geometry in lines:
        projected = shapely.transform(
            geometry, lambda xy: np.column_stack(transform.transform(xy[:, 0], xy[:, 1]))
        )
        for part in getattr(projected, "geoms", [projected]):
            xy = shapely.get_coordinates(part)
            # grid units: column and row as floats
            units = np.column_stack([(xy[:, 0] - t.c) / t.a, (xy[:, 1] - t.f) / t.e])
            pairs = itertools.pairwise(units) if len(units) > 1 else [(units[0], units[0])]
            for start, end in pairs:
                rows, cols = segment_cells(start, end)
                inside = (rows >= 0) & (rows < grid.height) & (cols >= 0) & (cols < grid.width)
                cells.append(rows[inside] * grid.width + cols[inside])
    return np.unique(np.concatenate(cells)) if cells else np.zeros(0, dtype=np.int64)


def filmed_before(field: Field, paths: Sequence[StrPath]) -> np.ndarray:
    """The cells (bool, flat, the field's) under the routes of every file of ``paths``. A file
    whose lines do not pass over the field's land is an InputDataError naming it."""
    filmed = np.zeros(field.grid.width * field.grid.height, dtype=bool)
    land = np.asarray(field.land).ravel() > 0
    for path in paths:
        lines, crs = read_flown_lines(path)
        cells = line_cells(field, lines, crs)
        if not land[cells].any():
            raise InputDataError(
                f"campaign.filmed: the routes of {path} do not pass over the region's land"
            )
        filmed[cells] = True
    return filmed
