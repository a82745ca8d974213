"""The track a drone flies for a route (docs/model.md section 11): its waypoints, their
altitudes and the length the schedule's airborne time is computed from.

A route is a sequence of field cells (base first and last). Its flight track is the
straight legs between the kept waypoints, each at an absolute altitude (m above mean sea
level); the drone flies it at :meth:`MissionSettings.speed_ms`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from pyproj import Transformer

from dronego.data.field import Field
from dronego.export.legs import clear_altitudes, simplify_route
from dronego.export.settings import MissionSettings

__all__ = ["FlightTrack", "MissionSettings", "flight_track", "lonlat_of"]


@dataclass(frozen=True)
class FlightTrack:
    """The track of one route: ``cells`` (flat field index of each waypoint's cell, base
    first and last), ``xy`` (waypoint positions in the field's CRS, m), ``altitude_m``
    (absolute altitude of each waypoint, m AMSL), ``length_m`` (3-D length of the legs, m),
    ``min_clearance_m`` (the lowest height above the terrain along the legs, m), ``lonlat``
    (waypoint longitude and latitude, degrees), ``route_cells`` (the route's cells, one
    waypoint each before simplification) and ``terrain_m`` (each waypoint's terrain, m AMSL)."""

    cells: np.ndarray
    xy: np.ndarray
    altitude_m: np.ndarray
    length_m: float
    min_clearance_m: float
    lonlat: np.ndarray | None = None
    route_cells: int = 0
    terrain_m: np.ndarray | None = None


@functools.lru_cache(maxsize=8)
def _to_lonlat(crs: str) -> Transformer:
    """The transformer from a grid CRS to EPSG:4326 (lon, lat), made once per CRS: making one
    takes longer than transforming a route."""
    return Transformer.from_crs(crs, "EPSG:4326", always_xy=True)


def lonlat_of(field: Field, xy: np.ndarray) -> np.ndarray:
    """Longitude and latitude (degrees, EPSG:4326) of points ``xy`` (n x 2, the field's CRS,
    m)."""
    lon, lat = _to_lonlat(str(field.grid.crs)).transform(xy[:, 0], xy[:, 1])
    return np.column_stack([lon, lat])


def flight_track(
    field: Field,
    route: np.ndarray,
    settings: MissionSettings,
) -> FlightTrack:
    """The flight track of ``route`` (flat cell indices, base first and last; consecutive
    cells are one K8 move or a two-cell move along an axis, which overflies the middle cell).

    Waypoints are the route's cells where a longer straight leg would not do: one that dips
    below ``settings.min_clearance_m`` above the terrain or strays more than
    ``settings.altitude_tolerance_m`` from terrain + ``settings.height_m`` anywhere along it,
    misses a cell the route is credited with (:func:`dronego.routes.geometry.route_cells`) or
    crosses a no-fly zone or the sea the route does not fly over
    (:func:`dronego.export.legs.simplify_route`). Each waypoint flies at its cell's terrain +
    ``height_m``, raised where a leg (a route's own move over a ridge) would still dip below
    ``min_clearance_m`` (:func:`dronego.export.legs.clear_altitudes`)."""
    route = np.ascontiguousarray(route, dtype=np.int64)
    width = field.grid.width
    elevation = np.ascontiguousarray(field.elevation).ravel()  # a view: no copy per route
    keep = simplify_route(
        route,
        width,
        elevation,
        np.ascontiguousarray(field.land).ravel(),
        np.ascontiguousarray(field.no_fly).ravel(),
        settings.height_m,
        settings.min_clearance_m,
        settings.altitude_tolerance_m,
    )
    cells = route[keep]
    terrain = elevation[cells].astype(np.float64)
    altitude = terrain + settings.height_m
    lowest = clear_altitudes(cells, width, elevation, altitude, settings.min_clearance_m)
    rows, cols = np.divmod(cells, width)
    t = field.grid.transform
    xy = np.column_stack([t.c + (cols + 0.5) * t.a, t.f + (rows + 0.5) * t.e])
    legs = np.sqrt((np.diff(xy, axis=0) ** 2).sum(axis=1) + np.diff(altitude) ** 2)
    return FlightTrack(
        cells,
        xy,
        altitude,
        float(legs.sum()),
        float(lowest),
        lonlat_of(field, xy),
        len(route),
        terrain,
    )
