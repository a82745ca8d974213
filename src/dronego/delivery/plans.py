"""The flight plans of the delivery paths (docs/model.md section 13): for every (base,
destination) path, a QGroundControl plan out (take off at the base, land at the destination)
and one back (take off at the destination, land at the base), with their GeoJSON records,
one KML document and the table of the plans.

A delivery path is a route like every other route of the project: flat field cell indices,
consecutive cells adjacent by an edge or a corner, from the base's cell to the destination's;
or its flight track made already (a path as flown round the no-fly zones,
:mod:`dronego.routes.flown`). The way back flies the same track in reverse: the same
waypoints at the same altitudes, so the same legs, length and clearance. Plans are made by the
reconnaissance plans' builder (:class:`~dronego.export.missions.PlanBuilder`) under the same
rules: the speed item, the clearance along every leg, the no-fly zones as geoFence and the
``missions.max_items`` check. Every day's sorties to a destination fly the same pair of
plans, which the schedule names (:func:`plan_file`).
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from dronego.errors import InputDataError
from dronego.export.flight import FlightTrack
from dronego.export.missions import PLAN_FACTS, PlanBuilder, kml_document, track_waypoints

#: The two legs of a delivery sortie: base to destination, destination to base.
LEGS = ("out", "back")
#: Columns of the plans' table: the plan's file, its path and leg, then the plan's facts.
TABLE_COLUMNS = ["plan", "base", "destination", "leg", *PLAN_FACTS]
#: Columns of a GeoJSON record of a plan, before its ``geometry``.
RECORD_COLUMNS = [
    "plan",
    "base",
    "destination",
    "leg",
    "drone",
    "takeoff",
    "landing",
    "speed_ms",
    "height_m",
    "length_m",
    "airborne_min",
    "min_clearance_m",
    "waypoints",
]
#: A destination id goes into file names: letters, digits, ``_`` and ``-`` only.
_ID = re.compile(r"[A-Za-z0-9_-]+")


def plan_file(base: int, destination: str, leg: str) -> str:
    """The file name of the ``leg`` ("out" or "back") plan of the path from ``base`` to
    ``destination`` (its id): ``base_{base}_{destination}_{leg}.plan``."""
    if leg not in LEGS:
        raise ValueError(f"a delivery leg is one of {', '.join(LEGS)}, not {leg!r}")
    return f"base_{int(base)}_{destination}_{leg}.plan"


def check_route(field: Any, route: np.ndarray, label: str) -> np.ndarray:
    """``route`` (flat cell indices of ``field``) as an int64 array, checked: at least two
    cells, every one inside the field and outside the no-fly zones, consecutive cells
    adjacent by an edge or a corner. Anything else is an :class:`InputDataError` naming
    ``label`` (the path) and the first bad cell or move (its position and row, column)."""
    cells = np.asarray(route)
    if cells.ndim != 1 or len(cells) < 2 or not np.issubdtype(cells.dtype, np.integer):
        raise InputDataError(
            f"delivery path {label}: expected at least two flat cell indices (integers), got "
            f"{cells.dtype} array of shape {cells.shape}"
        )
    cells = cells.astype(np.int64)
    height, width = field.grid.height, field.grid.width
    outside = np.flatnonzero((cells < 0) | (cells >= height * width))
    if len(outside):
        raise InputDataError(
            f"delivery path {label}: cell {int(cells[outside[0]])} at position "
            f"{int(outside[0])} lies outside the {height} x {width} field"
        )
    rows, cols = np.divmod(cells, width)
    step = np.maximum(np.abs(np.diff(rows)), np.abs(np.diff(cols)))
    bad = np.flatnonzero(step != 1)
    if len(bad):
        i = int(bad[0])
        raise InputDataError(
            f"delivery path {label}: the move from (row {rows[i]}, column {cols[i]}) to "
            f"(row {rows[i + 1]}, column {cols[i + 1]}) at position {i} is not to a cell "
            "adjacent by an edge or a corner"
        )
    fenced = np.flatnonzero(np.asarray(field.no_fly)[rows, cols] != 0)
    if len(fenced):
        i = int(fenced[0])
        raise InputDataError(
            f"delivery path {label}: cell (row {rows[i]}, column {cols[i]}) at position {i} "
            "lies in a no-fly zone"
        )
    return cells


def route_length_m(field: Any, route: np.ndarray) -> float:
    """The 3-D length (m) of a path's own moves: from cell centre to cell centre at constant
    height above the terrain, so each move counts its horizontal step (the cell size, times
    sqrt(2) on a diagonal) and the terrain's rise or fall between its cells."""
    rows, cols = np.divmod(np.asarray(route, dtype=np.int64), field.grid.width)
    size = float(field.grid.cell_size)
    terrain = np.asarray(field.elevation, dtype=np.float64)[rows, cols]
    flat = size * np.hypot(np.diff(rows), np.diff(cols))
    return float(np.sqrt(flat**2 + np.diff(terrain) ** 2).sum())


def reversed_track(track: FlightTrack) -> FlightTrack:
    """The flight track ``track`` flown the other way: its waypoints (cells, positions,
    altitudes, terrain) in reverse order. Its legs are the same segments, so its 3-D length
    and lowest clearance are the same, and each leg still fits the rules it was kept by
    (:func:`~dronego.export.flight.flight_track`: they do not depend on the direction)."""

    def back(values: np.ndarray | None) -> np.ndarray | None:
        return None if values is None else values[::-1].copy()

    return dataclasses.replace(
        track,
        cells=back(track.cells),
        xy=back(track.xy),
        altitude_m=back(track.altitude_m),
        lonlat=back(track.lonlat),
        terrain_m=back(track.terrain_m),
    )


def path_facts(builder: PlanBuilder, route: np.ndarray) -> dict[str, float | int]:
    """What a delivery path's plan flies, without making the plan: ``length_m`` (the flight
    track's 3-D length, m: :attr:`~dronego.export.flight.FlightTrack.length_m`, which the
    plans' table reports too), ``min_clearance_m`` (the lowest height above the terrain along
    its legs, m) and ``waypoints`` (the track's), the same out and back (the plan back flies
    the track reversed: :func:`reversed_track`). ``route``: the path's flat cells, the base's
    first (checked by :func:`check_route`)."""
    cells = check_route(builder.field, route, "given")
    track = builder.track(cells)
    return {
        "length_m": track.length_m,
        "min_clearance_m": track.min_clearance_m,
        "waypoints": len(track.cells),
    }


def _per_base(values: Mapping[int, Any] | Any, base: int, what: str) -> Any:
    """``values[base]`` for a mapping (a missing base is an :class:`InputDataError` naming
    ``what``), else ``values`` itself."""
    if not isinstance(values, Mapping):
        return values
    if base not in values:
        raise InputDataError(f"delivery plans: no {what} given for base {base}")
    return values[base]


def _pairs(sorties: pd.DataFrame) -> list[tuple[int, str]]:
    """The distinct (base, destination) pairs of ``sorties`` in their first order."""
    missing = [c for c in ("base", "destination") if c not in sorties.columns]
    if missing:
        raise InputDataError(
            f"delivery sorties: missing column(s) {missing}; expected base and destination"
        )
    pairs = []
    for base, destination in zip(sorties["base"], sorties["destination"], strict=True):
        if not _ID.fullmatch(str(destination)):
            raise InputDataError(
                f"delivery sorties: destination id {destination!r} (base {base}) goes into "
                "plan file names: use letters, digits, _ and - only"
            )
        pair = (int(base), str(destination))
        if pair not in pairs:
            pairs.append(pair)
    return pairs


def check_track(builder: PlanBuilder, track: FlightTrack, label: str) -> FlightTrack:
    """A flight track made elsewhere (a path as flown, :mod:`dronego.routes.flown`), checked
    against the plans' rules: at least two waypoints with their longitude, latitude and
    terrain, every waypoint's cell inside the field and outside the no-fly zones, and
    ``missions.min_clearance_m`` kept along its legs. Anything else is an
    :class:`InputDataError` naming ``label`` (the path)."""
    cells = np.asarray(track.cells)
    if len(cells) < 2 or track.lonlat is None or track.terrain_m is None:
        raise InputDataError(
            f"delivery path {label}: its flight track needs at least two waypoints with their "
            f"longitude, latitude and terrain; got {len(cells)} waypoint(s)"
        )
    field = builder.field
    if ((cells < 0) | (cells >= field.grid.height * field.grid.width)).any():
        raise InputDataError(f"delivery path {label}: a waypoint lies outside the field")
    fenced = np.flatnonzero(np.asarray(field.no_fly).ravel()[cells] != 0)
    if len(fenced):
        row, col = divmod(int(cells[fenced[0]]), field.grid.width)
        raise InputDataError(
            f"delivery path {label}: waypoint {int(fenced[0])} (row {row}, column {col}) lies "
            "in a no-fly zone"
        )
    lowest = builder.settings.min_clearance_m
    if not track.min_clearance_m >= lowest - 1e-6:
        raise InputDataError(
            f"delivery path {label}: its flight track comes {track.min_clearance_m:.2f} m above "
            f"the terrain, below missions.min_clearance_m ({lowest:g} m)"
        )
    return track


def _track_out(
    builder: PlanBuilder,
    pair: tuple[int, str],
    routes: Mapping[tuple[int, str], np.ndarray],
    tracks: Mapping[tuple[int, str], FlightTrack],
    label: str,
) -> tuple[FlightTrack, float]:
    """The track out of ``pair`` and the length (m) of the path it flies: the track given
    in ``tracks`` (its own length), else the track of the route in ``routes`` (the 3-D length
    of the route's moves, :func:`route_length_m`)."""
    if pair in tracks:
        track = check_track(builder, tracks[pair], label)
        return track, track.length_m
    if pair not in routes:
        raise InputDataError(f"delivery plans: no path given for {label}")
    out = check_route(builder.field, routes[pair], label)
    return builder.track(out), route_length_m(builder.field, out)


def _speed(builder: PlanBuilder, speed_ms: Mapping[int, float] | float, base: int) -> float:
    """The ground speed (m/s) of ``base``'s plans, in (0, ``missions.max_speed_ms``]."""
    speed = float(_per_base(speed_ms, base, "speed"))
    if not 0 < speed <= builder.settings.max_speed_ms:
        raise InputDataError(
            f"delivery plans: speed {speed} m/s for base {base} is not in (0, "
            f"{builder.settings.max_speed_ms:g}] (config key missions.max_speed_ms)"
        )
    return speed


def delivery_plans(
    builder: PlanBuilder,
    sorties: pd.DataFrame,
    routes: Mapping[tuple[int, str], np.ndarray],
    speed_ms: Mapping[int, float] | float,
    drone_types: Mapping[int, str],
    tracks: Mapping[tuple[int, str], FlightTrack] | None = None,
) -> tuple[dict[str, dict[str, Any]], list[dict[str, Any]], str, pd.DataFrame]:
    """The flight plans of the delivery paths, two per (base, destination) of ``sorties``
    (columns base and destination; a pair listed again is planned once).

    ``routes[(base, destination)]``: the path out (flat cells, the base's first, the
    destination's last; :func:`check_route`), flown as :meth:`PlanBuilder.track` makes its
    track; or ``tracks[(base, destination)]``: the track out made already (a path as flown,
    :func:`check_track`), which is used where both are given. The plan back flies the track
    out reversed (:func:`reversed_track`). ``speed_ms``: the ground speed the plans set
    (m/s), per base or one for all, in (0, ``missions.max_speed_ms``]; ``drone_types``: the
    delivery drone of each base (named in the records and the KML). Each plan lands at its
    track's end (``end="land"``).

    Returns the QGroundControl plans by file name (:func:`plan_file`), one GeoJSON-ready
    record per plan (:data:`RECORD_COLUMNS` and ``geometry``, a 3-D LineString of the track:
    lon, lat in EPSG:4326 and altitude in m AMSL), the KML document of all the tracks (one
    placemark per plan, named as its file without .plan) and the table of the plans
    (:data:`TABLE_COLUMNS`). Bad input is an :class:`InputDataError` naming the path; a plan
    over ``missions.max_items`` a :class:`~dronego.errors.ConfigError` naming the plan."""
    from shapely.geometry import LineString

    height_m = builder.settings.height_m
    plans, records, placemarks, table = {}, [], [], []
    for base, destination in _pairs(sorties):
        label = f"base {base} -> {destination}"
        track_out, route_m = _track_out(builder, (base, destination), routes, tracks or {}, label)
        speed = _speed(builder, speed_ms, base)
        drone = str(_per_base(drone_types, base, "delivery drone"))
        ends = {"out": (f"base {base}", destination), "back": (destination, f"base {base}")}
        for leg, track in (("out", track_out), ("back", reversed_track(track_out))):
            name = plan_file(base, destination, leg).removesuffix(".plan")
            plan, facts = builder.track_plan(name, track, speed, route_m, end="land")
            plans[facts["plan"]] = plan
            points = track_waypoints(track)
            takeoff, landing = ends[leg]
            placemarks.append(
                (
                    name,
                    f"delivery {leg}, {takeoff} to {landing}, drone {drone}: "
                    f"{track.length_m / 1000:.2f} km flown at {height_m:g} m above ground and "
                    f"{speed:.1f} m/s, lowest clearance {track.min_clearance_m:.1f} m, "
                    f"landing at {landing}",
                    points,
                )
            )
            records.append(
                {
                    "plan": facts["plan"],
                    "base": base,
                    "destination": destination,
                    "leg": leg,
                    "drone": drone,
                    "takeoff": takeoff,
                    "landing": landing,
                    "speed_ms": speed,
                    "height_m": height_m,
                    "length_m": facts["length_m"],
                    "airborne_min": facts["airborne_min"],
                    "min_clearance_m": facts["min_clearance_m"],
                    "waypoints": facts["waypoints"],
                    "geometry": LineString([(lon, lat, alt) for lat, lon, alt in points]),
                }
            )
            table.append({"base": base, "destination": destination, "leg": leg, **facts})
    kml = kml_document("DroneGo delivery paths", placemarks)
    return plans, records, kml, pd.DataFrame(table, columns=TABLE_COLUMNS)
