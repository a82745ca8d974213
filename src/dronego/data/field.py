"""Build the field: the raster of elevation, road importance and land the drones walk on.

docs/model.md section 2. Everything is on one :class:`~dronego.data.grid.Grid` in an
equal-area projection with square cells (metres).
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import geopandas as gpd
import numpy as np
import rasterio
import rasterio.features
import shapely
from pyproj import Transformer
from scipy import ndimage
from shapely.geometry import box

from dronego.data import elevation as elev
from dronego.data.grid import AUTO_CRS, Grid, grid_for_bounds, resolve_crs
from dronego.data.no_fly import no_fly_summary, rasterize_no_fly
from dronego.errors import InputDataError
from dronego.files import atomic_path

log = logging.getLogger(__name__)

#: Band names of the field GeoTIFF, in band order.
BANDS = ("elevation", "importance", "land", "elevation_source", "no_fly")
BAND_UNITS = {"elevation": "m", "importance": "", "land": "", "elevation_source": "", "no_fly": ""}


@dataclass
class Field:
    """The walkable field. Arrays have the grid's shape (rows, columns).

    elevation: metres above sea level (float32; 0 on sea);
    importance: road importance weight of the cell (float32; 0 off road and on sea);
    land: 1 where a drone may fly (uint8: land outside every no-fly zone); elevation_source:
    codes of :data:`dronego.data.elevation.SOURCE_NAMES` (uint8); no_fly: 1 on the cells a
    no-fly zone touches (uint8; such a cell has land 0 and importance 0, its elevation is
    kept; all 0 when there is no zone).
    """

    grid: Grid
    elevation: np.ndarray
    importance: np.ndarray
    land: np.ndarray
    elevation_source: np.ndarray
    no_fly: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.no_fly is None:
            self.no_fly = np.zeros(self.land.shape, dtype=np.uint8)

    def ground(self) -> np.ndarray:
        """Boolean mask of the ground: the land cells and the land cells that a no-fly zone
        took out of the land (they keep their elevation and elevation source)."""
        return (self.land == 1) | ((self.no_fly == 1) & (self.elevation_source != elev.SOURCE_NONE))

    def band(self, name: str) -> np.ndarray:
        """One layer by its band name."""
        return getattr(self, name)


def region_land(land: gpd.GeoDataFrame, bbox: Sequence[float]) -> shapely.Geometry:
    """Land of the region: the land outline (any CRS) clipped to ``bbox`` (lon/lat W, S, E, N),
    returned in EPSG:4326."""
    outline = shapely.union_all(land.to_crs("EPSG:4326").geometry.values)
    clipped = shapely.intersection(outline, box(*bbox))
    if clipped.is_empty:
        raise InputDataError(f"the land outline does not intersect region.bbox {list(bbox)}")
    return clipped


def field_grid(
    bbox: Sequence[float],
    land: shapely.Geometry | None,
    crs: str,
    cell_size_m: float,
    margin_m: float,
) -> Grid:
    """The grid covering the region's land (or the whole bbox when no outline is given),
    widened by ``margin_m`` metres and snapped to multiples of ``cell_size_m``."""
    area = land if land is not None else box(*bbox)
    projected = gpd.GeoSeries([area], crs="EPSG:4326").to_crs(crs)
    bounds = tuple(float(v) for v in projected.total_bounds)
    return grid_for_bounds(bounds, cell_size_m, margin_m, crs)


def rasterize_land(land: shapely.Geometry, grid: Grid) -> np.ndarray:
    """1 where a cell's centre lies inside the land polygon (EPSG:4326), else 0 (uint8)."""
    projected = gpd.GeoSeries([land], crs="EPSG:4326").to_crs(grid.crs).iloc[0]
    return rasterio.features.rasterize(
        [(projected, 1)], out_shape=grid.shape, transform=grid.transform, fill=0, dtype="uint8"
    )


#: How land is found without a land outline (docs/model.md section 2), as the summary states it.
ELEVATION_LAND_RULE = (
    "elevation: sea is every cell at or below 0 m or without elevation that is 8-connected to "
    "the grid's edge through such cells; land is every other cell with an elevation (so a "
    "closed depression at or below 0 m is land), on each 8-connected landmass holding at least "
    "one road cell; landmasses without a road cell are dropped. A cell whose centre lies outside "
    "every DEM file has no elevation (it is never filled from its neighbours, unlike a void "
    "inside a DEM), so it is never land"
)
#: How land is found from a land outline.
OUTLINE_LAND_RULE = (
    "outline: land is every cell whose centre lies inside the land outline clipped to "
    "region.bbox, whatever its elevation"
)
#: Which land the drones may fly over, as the summary states it.
FLYABLE_RULE = "land cells outside every no-fly zone (band land = 1)"

_EIGHT = np.ones((3, 3), dtype=bool)


def edge_sea(elevation: np.ndarray) -> np.ndarray:
    """The sea of a grid without a land outline (bool): the cells at or below 0 m or without
    elevation (NaN) that are 8-connected to the grid's edge through such cells. A region
    whose edge is all above 0 m (inland) has no sea, and a closed depression is not sea."""
    low = np.isnan(elevation) | (elevation <= 0)
    labels, _ = ndimage.label(low, structure=_EIGHT)
    edge = np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]])
    return np.isin(labels, np.unique(edge[edge > 0]))


def road_landmasses(
    elevation: np.ndarray, importance: np.ndarray
) -> tuple[np.ndarray, dict[str, Any]]:
    """Land from ``elevation`` (m, NaN where unknown) by :data:`ELEVATION_LAND_RULE`: the cells
    with an elevation outside :func:`edge_sea`, on every 8-connected landmass that holds a
    cell of positive ``importance`` (a road cell). Returns the land mask (uint8) and the
    summary block: the rule, the landmasses kept (cells, road cells; largest first) and the
    number and cells of the landmasses dropped. The mask is all 0 when no landmass holds a
    road cell (:func:`build_field` then stops with :func:`no_road_error`)."""
    candidates = ~np.isnan(elevation) & ~edge_sea(elevation)
    labels, count = ndimage.label(candidates, structure=_EIGHT)
    if count == 0:
        raise InputDataError(
            "no land: every cell with an elevation is at or below 0 m and connects to the "
            "grid's edge (give a land outline, data.files.land, for a region below sea level)"
        )
    cells = np.bincount(labels.ravel(), minlength=count + 1)
    roads = np.bincount(labels.ravel(), weights=(importance > 0).ravel(), minlength=count + 1)
    kept = [i for i in range(1, count + 1) if roads[i] > 0]
    kept.sort(key=lambda i: -cells[i])
    dropped = [i for i in range(1, count + 1) if roads[i] == 0]
    mask = np.isin(labels, kept).astype(np.uint8)
    block = {
        "rule": ELEVATION_LAND_RULE,
        "flyable": FLYABLE_RULE,
        "landmasses": [{"cells": int(cells[i]), "road_cells": int(roads[i])} for i in kept],
        "landmasses_dropped": len(dropped),
        "cells_dropped": int(cells[dropped].sum()) if dropped else 0,
    }
    return mask, block


def road_weight(highway: str, weights: Mapping[str, float]) -> float:
    """Importance weight of an OSM ``highway`` class: its own weight when ``weights`` lists it,
    else a ``*_link`` takes its parent's; unknown 0."""
    if highway in weights:
        return float(weights[highway])
    parent = highway.removesuffix("_link")
    return float(weights.get(parent, 0.0))


def no_road_error(roads: gpd.GeoDataFrame, weights: Mapping[str, float]) -> InputDataError:
    """The error of a region where no road of a weighted class reaches a (land) cell: it names
    the classes the roads input holds (with their ways) and the config keys to change."""
    found = roads["highway"].astype(str).value_counts() if "highway" in roads.columns else {}
    held = ", ".join(f"{name} ({int(n)} ways)" for name, n in found.items()) or "no way at all"
    return InputDataError(
        f"no road of a weighted class ({', '.join(weights)}) reaches a land cell of the field; "
        f"the roads input holds {held}. Give the classes to film a weight in field.importance "
        "(and list them in data.highway_classes), or check region.bbox and the land against "
        "the roads input"
    )


def uncovered_road_error(stray: np.ndarray, uncovered: np.ndarray, grid: Grid) -> InputDataError:
    """The error of a region without a land outline where road cells (``stray``, bool) lie
    outside every DEM: it names how many, one of them (lat/lon of its centre), the share of
    the grid that the DEMs leave uncovered (``uncovered``, bool) and the fix."""
    rows, cols = np.nonzero(stray)
    xs, ys = grid.centres()
    to_lonlat = Transformer.from_crs(grid.crs, "EPSG:4326", always_xy=True)
    lon, lat = to_lonlat.transform(xs[rows[0], cols[0]], ys[rows[0], cols[0]])
    return InputDataError(
        f"{len(rows)} road cells lie outside every DEM (e.g. the cell at lat {lat:.5f}, "
        f"lon {lon:.5f}), where {100 * uncovered.mean():.1f} % of the grid is uncovered: "
        "without a land outline such a cell would be sea, and a road says it is land; add the "
        "DEM tiles that cover them (data.files.elevation), or shrink region.bbox"
    )


def road_importance(
    roads: gpd.GeoDataFrame, grid: Grid, weights: Mapping[str, float], buffer_m: float
) -> np.ndarray:
    """Rasterise roads buffered by ``buffer_m`` metres: a cell whose centre lies in a buffer
    takes that road class's weight; where classes overlap the highest weight wins (float32).
    All 0 when no road of a weighted class lies inside the grid (:func:`build_field` then
    stops with :func:`no_road_error`)."""
    if "highway" not in roads.columns:
        raise InputDataError("roads layer has no 'highway' attribute")
    roads = roads.to_crs(grid.crs)
    weight = roads["highway"].astype(str).map(lambda h: road_weight(h, weights))
    roads = roads.assign(weight=weight)[weight > 0]
    out = np.zeros(grid.shape, dtype=np.float32)
    if roads.empty:
        return out
    # Burn in ascending weight so that a heavier class overwrites a lighter one.
    for w, group in sorted(roads.groupby("weight"), key=lambda item: item[0]):
        buffered = shapely.buffer(group.geometry.values, buffer_m)
        mask = rasterio.features.geometry_mask(
            buffered, out_shape=grid.shape, transform=grid.transform, invert=True
        )
        out[mask] = w
    return out


@dataclass(frozen=True)
class FieldSettings:
    """How the field is built (config ``field.*`` and ``region.bbox``).

    ``bbox``: west, south, east, north (degrees, EPSG:4326); ``crs``: the equal-area grid's
    CRS, resolved (``field.crs: auto`` becomes :func:`~dronego.data.grid.auto_crs` of the
    bbox; ``crs_auto`` says so); ``cell_size_m`` and ``margin_m`` (around the land, m);
    ``weights``: importance of each OSM road class; ``road_buffer_m``: a cell is a road cell
    within this distance (m) of a road; ``contour_attribute``: the contour layer's elevation field;
    ``fill_max_distance_m``: how far (m) land cells without a DEM value are filled from their
    neighbours when there is no land outline.
    """

    bbox: tuple[float, float, float, float]
    crs: str
    cell_size_m: float
    margin_m: float
    weights: Mapping[str, float]
    road_buffer_m: float
    contour_attribute: str = "Contour"
    fill_max_distance_m: float = 1000.0
    crs_auto: bool = False

    @classmethod
    def from_config(cls, field: Mapping[str, Any], bbox: Sequence[float]) -> FieldSettings:
        """From the config's ``field`` section and ``region.bbox`` (``field.crs: auto``
        resolved here, once)."""
        return cls(
            bbox=tuple(bbox),
            crs=resolve_crs(field["crs"], bbox),
            cell_size_m=field["cell_size_m"],
            margin_m=field["margin_m"],
            weights=field["importance"],
            road_buffer_m=field["road_buffer_m"],
            contour_attribute=field["contour_attribute"],
            fill_max_distance_m=field["fill_max_distance_m"],
            crs_auto=field["crs"].strip().lower() == AUTO_CRS,
        )


def build_field(
    settings: FieldSettings,
    *,
    tiles: Sequence[str | os.PathLike[str]],
    roads: gpd.GeoDataFrame,
    land: gpd.GeoDataFrame | None = None,
    contours: gpd.GeoDataFrame | None = None,
    no_fly: gpd.GeoDataFrame | None = None,
) -> tuple[Field, dict[str, Any]]:
    """Build the field of docs/model.md section 2 with ``settings``.

    Land is the outline ``land`` clipped to the bbox when given (:data:`OUTLINE_LAND_RULE`),
    otherwise found from the elevation (:func:`road_landmasses`: every landmass with a road
    cell; an inland region has no sea). Elevation is the DEM
    mosaic (``tiles``) averaged onto the grid; land cells without a DEM value are filled by
    linear interpolation of the contour lines (coastline = 0 m) when
    ``contours`` is given (needs ``land``), else from the surrounding values. Without
    ``land``, only the voids inside a DEM's footprint are filled
    (:func:`~dronego.data.elevation.footprint_mask`): a cell whose centre lies outside every
    DEM is sea, and such a cell inside the bbox that holds a road is an
    :class:`InputDataError` (:func:`uncovered_road_error`). The share of the grid outside
    every DEM and made sea is logged and recorded in the ``land`` block
    (``uncovered_sea_share``, 0..1, and ``uncovered_sea_km2``). Road importance comes
    from ``roads`` (OSM highways). Every cell that a polygon of ``no_fly``
    (no-fly zones from :func:`dronego.data.no_fly.read_no_fly`, any CRS) touches gets
    no_fly 1, land 0 and importance 0 (its elevation is kept).
    No road cell of a weighted class on land is an :class:`InputDataError`
    (:func:`no_road_error`). Returns the field and diagnostics (the ``crs`` rule, the ``land``
    block, e.g. contour-vs-DEM agreement, and the ``no_fly`` block of
    :func:`dronego.data.no_fly.no_fly_summary`).
    """
    bbox, crs, margin_m = settings.bbox, settings.crs, settings.margin_m
    cell_size_m, weights, road_buffer_m = (
        settings.cell_size_m,
        settings.weights,
        settings.road_buffer_m,
    )
    contour_attribute = settings.contour_attribute
    fill_max_distance_m = settings.fill_max_distance_m
    land_geom = region_land(land, bbox) if land is not None else None
    grid = field_grid(bbox, land_geom, crs, cell_size_m, margin_m)
    log.info("grid %d rows x %d columns of %.0f m", grid.height, grid.width, grid.cell_size)

    dem = elev.mosaic_to_grid(tiles, grid)
    has_dem = ~np.isnan(dem)
    uncovered = ~elev.footprint_mask(tiles, grid)
    log.info(
        "DEM values on %.1f %% of the grid; %.1f %% of it outside every DEM",
        100 * has_dem.mean(),
        100 * uncovered.mean(),
    )
    source = np.where(has_dem, elev.SOURCE_DEM, elev.SOURCE_NONE).astype(np.uint8)
    elevation = np.where(has_dem, dem, np.nan).astype(np.float32)
    fill_cells = max(1, math.ceil(fill_max_distance_m / grid.cell_size))
    diagnostics: dict[str, Any] = {
        "crs_rule": "auto: equal-area CRS centred on region.bbox (dronego.data.grid.auto_crs)"
        if settings.crs_auto
        else "field.crs"
    }
    importance = road_importance(roads, grid, weights, road_buffer_m)
    if land_geom is None:
        # Without an outline a cell outside every DEM is sea: a road there (inside the
        # region's bbox; the margin beyond it is not the region's) says the DEMs miss land.
        stray = uncovered & (importance > 0) & (rasterize_land(box(*bbox), grid) == 1)
        if stray.any():
            raise uncovered_road_error(stray, uncovered, grid)

    if land_geom is not None:
        land_mask = rasterize_land(land_geom, grid)
        diagnostics["land"] = {"rule": OUTLINE_LAND_RULE, "flyable": FLYABLE_RULE}
    else:
        filled = elev.fill_from_neighbours(elevation, has_dem, fill_cells)
        # Only the voids inside a DEM are filled; outside every DEM there is no elevation.
        filled[uncovered] = np.nan
        land_mask, diagnostics["land"] = road_landmasses(filled, importance)
        elevation = np.where(land_mask == 1, filled, elevation)
        source[(land_mask == 1) & ~has_dem] = elev.SOURCE_NEIGHBOURS
        if contours is not None:
            log.warning("contours are used only with a land outline (the coastline is 0 m)")
    on_land = land_mask == 1
    if not importance[on_land].any():
        raise no_road_error(roads, weights)
    made_sea = uncovered & ~on_land
    sea_km2 = float(made_sea.sum()) * grid.cell_size**2 / 1e6
    diagnostics["land"]["uncovered_sea_share"] = round(float(made_sea.mean()), 4)
    diagnostics["land"]["uncovered_sea_km2"] = round(sea_km2, 2)
    if made_sea.any():
        log.warning(
            "%.1f %% of the grid's cells (%.2f km²) lie outside every DEM and off the land: "
            "they are sea",
            100 * made_sea.mean(),
            sea_km2,
        )

    gap = on_land & np.isnan(elevation)
    if contours is not None and land_geom is not None:
        xs, ys = grid.centres()
        xmin, ymin, xmax, ymax = grid.bounds
        pad = 10 * grid.cell_size + margin_m
        layer = contours.to_crs(grid.crs).cx[xmin - pad : xmax + pad, ymin - pad : ymax + pad]
        coast = (
            gpd.GeoSeries(
                [shapely.union_all(land.to_crs("EPSG:4326").geometry.values)], crs="EPSG:4326"
            )
            .to_crs(grid.crs)
            .iloc[0]
            .boundary
        )
        coast = shapely.intersection(coast, box(xmin - pad, ymin - pad, xmax + pad, ymax + pad))
        points, values = elev.contour_points(layer, contour_attribute, coast, grid.cell_size)
        log.info(
            "interpolating %d contour and coastline points onto %d land cells",
            len(points),
            int(on_land.sum()),
        )
        targets = np.column_stack([xs[on_land], ys[on_land]])
        surface = np.full(grid.shape, np.nan, dtype=np.float32)
        surface[on_land] = elev.interpolate_points(points, values, targets)
        both = on_land & has_dem
        diagnostics["contours_vs_dem"] = elev.agreement(dem[both], surface[both])
        elevation[gap] = surface[gap]
        source[gap] = elev.SOURCE_CONTOURS
    elif gap.any():
        filled = elev.fill_from_neighbours(elevation, ~np.isnan(elevation), max(grid.shape))
        elevation[gap] = filled[gap]
        source[gap] = elev.SOURCE_NEIGHBOURS
    still = on_land & np.isnan(elevation)
    if still.any():
        raise InputDataError(f"{int(still.sum())} land cells have no elevation from any source")

    elevation = np.where(on_land, elevation, 0.0).astype(np.float32)
    source = np.where(on_land, source, elev.SOURCE_NONE).astype(np.uint8)
    importance[~on_land] = 0.0
    land_mask = land_mask.astype(np.uint8)
    zones: list[dict] = []
    no_fly_mask = np.zeros(grid.shape, dtype=np.uint8)
    if no_fly is not None:
        no_fly_mask, zones = rasterize_no_fly(no_fly, grid)
    diagnostics["no_fly"] = no_fly_summary(zones, no_fly_mask, land_mask, importance)
    field = close_no_fly(Field(grid, elevation, importance, land_mask, source), no_fly_mask)
    return field, diagnostics


def close_no_fly(field: Field, no_fly: np.ndarray) -> Field:
    """A copy of ``field`` with the cells where ``no_fly`` is 1 (the cells a no-fly zone
    touches) closed: their no_fly 1, land 0 and importance 0, so that no walk, planned route,
    reach or campaign enters or films them; elevation and elevation source are kept (flight
    plans sample the terrain). Cells already closed stay closed."""
    closed = (np.asarray(no_fly) == 1) | (field.no_fly == 1)
    return Field(
        field.grid,
        field.elevation.copy(),
        np.where(closed, 0.0, field.importance).astype(np.float32),
        np.where(closed, 0, field.land).astype(np.uint8),
        field.elevation_source.copy(),
        closed.astype(np.uint8),
    )


def write_field(field: Field, path: str | os.PathLike[str]) -> None:
    """Write the field as one float32 GeoTIFF with named bands (see :data:`BANDS`), atomically."""
    profile = {
        "driver": "GTiff",
        "width": field.grid.width,
        "height": field.grid.height,
        "count": len(BANDS),
        "dtype": "float32",
        "crs": field.grid.crs,
        "transform": field.grid.transform,
        "compress": "deflate",
        "tiled": True,
        "blockxsize": 256,
        "blockysize": 256,
    }
    with atomic_path(path) as tmp, rasterio.open(tmp, "w", **profile) as dst:
        for i, name in enumerate(BANDS, start=1):
            dst.write(field.band(name).astype(np.float32), i)
            dst.set_band_description(i, name)
            dst.update_tags(i, name=name, units=BAND_UNITS[name])
        dst.update_tags(
            elevation_source_codes=";".join(f"{k}={v}" for k, v in elev.SOURCE_NAMES.items()),
            description=(
                "DroneGo field: elevation (m), road importance, land, elevation source, no-fly"
            ),
        )


def read_field(path: str | os.PathLike[str]) -> Field:
    """Read a field GeoTIFF written by :func:`write_field`."""
    with rasterio.open(path) as src:
        names = list(src.descriptions)
        missing = [b for b in BANDS if b not in names]
        if missing:
            raise InputDataError(f"{path}: field GeoTIFF lacks band(s) {missing} (has {names})")
        grid = Grid(
            crs=src.crs.to_wkt(), transform=src.transform, width=src.width, height=src.height
        )
        arrays = {b: src.read(names.index(b) + 1) for b in BANDS}
    return Field(
        grid,
        arrays["elevation"].astype(np.float32),
        arrays["importance"].astype(np.float32),
        arrays["land"].astype(np.uint8),
        arrays["elevation_source"].astype(np.uint8),
        arrays["no_fly"].astype(np.uint8),
    )


def road_class_counts(roads: gpd.GeoDataFrame, weights: Mapping[str, float]) -> list[dict]:
    """Per class of ``weights``: its weight and how many ways of the roads input carry it
    (the class itself or its ``*_link``). A class with 0 ways weighs nothing on the field."""
    parents = roads["highway"].astype(str).str.removesuffix("_link")
    counts = parents.value_counts()
    return [
        {"class": name, "weight": round(float(weight), 6), "ways": int(counts.get(name, 0))}
        for name, weight in weights.items()
    ]


def unweighted_road_classes(roads: gpd.GeoDataFrame, weights: Mapping[str, float]) -> list[dict]:
    """The road classes of the roads input that weigh nothing (:func:`road_weight` 0) and how
    many ways each has, most ways first: what ``field.importance`` could add."""
    classes = roads["highway"].astype(str)
    counts = classes[classes.map(lambda h: road_weight(h, weights)) == 0].value_counts()
    return [{"class": str(name), "ways": int(n)} for name, n in counts.items()]


def field_summary(
    field: Field, weights: Mapping[str, float], diagnostics: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """Summary figures of a field: shape, cell size, CRS, land cells, road cells per weight,
    elevation range (m) on land and the share of land cells per elevation source."""
    on_land = field.land == 1
    roads = []
    values, counts = np.unique(field.importance[field.importance > 0], return_counts=True)
    for value, count in zip(values, counts, strict=True):
        classes = sorted(k for k, w in weights.items() if math.isclose(w, value, rel_tol=1e-6))
        roads.append({"weight": round(float(value), 6), "classes": classes, "cells": int(count)})
    land_sources = field.elevation_source[on_land]
    n_land = int(on_land.sum())
    return {
        "shape": {"rows": field.grid.height, "columns": field.grid.width},
        "cell_size_m": field.grid.cell_size,
        "crs": field.grid.crs,
        "bounds_m": [round(v, 1) for v in field.grid.bounds],
        "land_cells": n_land,
        "land_area_km2": round(n_land * field.grid.cell_size**2 / 1e6, 1),
        "road_cells": int((field.importance > 0).sum()),
        "road_cells_per_weight": roads,
        "elevation_m": {
            "min": round(float(field.elevation[on_land].min()), 1),
            "max": round(float(field.elevation[on_land].max()), 1),
        },
        "elevation_source_share": {
            name: round(float((land_sources == code).sum()) / n_land, 4)
            for code, name in elev.SOURCE_NAMES.items()
            if code != elev.SOURCE_NONE
        },
        **dict(diagnostics or {}),
    }
