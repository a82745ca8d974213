"""Flight-tool exports of chosen routes: KML and QGroundControl mission plans (.plan JSON),
and the table of the plans (``plans.csv``, docs/outputs.md).

A plan flies a route's flight track (:func:`dronego.export.flight.flight_track`): take off at
the base, set the ground speed the schedule uses (MAV_CMD_DO_CHANGE_SPEED), fly the track's
waypoints at their absolute altitudes above mean sea level (MAVLink frame MAV_FRAME_GLOBAL,
QGroundControl altitude mode "AMSL"), then return to launch (a reconnaissance sortie) or land at
the track's last waypoint (``end="land"``: a delivery leg, which ends away from its take-off).
The no-fly zones are the plan's geoFence exclusion polygons.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

import numpy as np

from dronego.data.field import Field
from dronego.errors import ConfigError
from dronego.export.flight import FlightTrack, MissionSettings, flight_track

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_FRAME_GLOBAL = 0
MAV_FRAME_MISSION = 2
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
#: MAV_CMD_DO_CHANGE_SPEED's param1: the speed set is the ground speed.
SPEED_TYPE_GROUND = 1
QGC_ALTITUDE_MODE_RELATIVE = 1
QGC_ALTITUDE_MODE_AMSL = 2
QGC_FIRMWARE_PX4 = 12
QGC_VEHICLE_MULTIROTOR = 2
#: How a plan may end (``end``): return to launch, or land at the track's last waypoint.
PLAN_ENDS = ("rtl", "land")

#: Columns of ``plans.csv`` after the sortie's own (plan, base, sortie, drone...).
PLAN_FACTS = [
    "items",
    "waypoints",
    "cells",
    "speed_ms",
    "length_m",
    "airborne_min",
    "route_m",
    "min_clearance_m",
    "fenced_zones",
]


def track_waypoints(track: FlightTrack) -> np.ndarray:
    """(lat, lon, altitude AMSL in m) of every waypoint of a flight track."""
    return np.column_stack([track.lonlat[:, 1], track.lonlat[:, 0], track.altitude_m])


def fence_polygons(zones: Any) -> list[dict[str, Any]]:
    """The QGroundControl geoFence exclusion polygons of the no-fly ``zones`` (a GeoDataFrame
    of polygons in EPSG:4326, :func:`dronego.data.no_fly.read_no_fly`; None: no zone): each
    polygon's outer ring as [lat, lon] vertices, without the closing repeat."""
    if zones is None:
        return []
    polygons = []
    for polygon in zones.geometry:
        ring = list(polygon.exterior.coords)[:-1]
        polygons.append(
            {
                "inclusion": False,
                "polygon": [[float(lat), float(lon)] for lon, lat, *_ in ring],
                "version": 1,
            }
        )
    return polygons


def _item(
    jump_id: int,
    command: int,
    frame: int,
    params: list,
    altitude: float,
    mode: int = QGC_ALTITUDE_MODE_AMSL,
) -> dict:
    return {
        "AMSLAltAboveTerrain": None,
        "Altitude": altitude,
        "AltitudeMode": mode,
        **_command(jump_id, command, frame, params),
    }


def _command(jump_id: int, command: int, frame: int, params: list) -> dict:
    return {
        "autoContinue": True,
        "command": command,
        "doJumpId": jump_id,
        "frame": frame,
        "params": params,
        "type": "SimpleItem",
    }


def _check_end(end: str) -> None:
    """Raise :class:`ValueError` unless ``end`` is one of :data:`PLAN_ENDS`."""
    if end not in PLAN_ENDS:
        raise ValueError(f"a plan's end is one of {', '.join(PLAN_ENDS)}, not {end!r}")


def plan_items(waypoints: int, end: str = "rtl") -> int:
    """The mission items of a plan of ``waypoints`` track waypoints (the take-off's first):
    take-off, the speed, every waypoint after the take-off's, and the end: return to launch
    (``end="rtl"``) or land at the last waypoint (``end="land"``), one item either way."""
    _check_end(end)
    return waypoints + 2


def qgc_plan(
    name: str,
    track: FlightTrack,
    settings: MissionSettings,
    speed_ms: float,
    fences: Sequence[dict[str, Any]] = (),
    end: str = "rtl",
) -> dict[str, Any]:
    """The QGroundControl plan ``name`` of a flight track: take off at its first waypoint
    (the plan's home) to that waypoint's height above the ground (``settings.height_m``
    unless raised), set the ground speed ``speed_ms`` (m/s), fly every later waypoint at its
    AMSL altitude, then return to launch (``end="rtl"``) or land at the last waypoint
    (``end="land"``: MAV_CMD_NAV_LAND at its latitude and longitude, its altitude the ground
    there, m AMSL; the autopilot descends until it touches down). ``fences``:
    :func:`fence_polygons`. More items than ``settings.max_items`` is a :class:`ConfigError`
    naming the plan and its count; an ``end`` not in :data:`PLAN_ENDS` a ValueError."""
    waypoints = track_waypoints(track)
    count = plan_items(len(waypoints), end)
    if count > settings.max_items:
        raise ConfigError(
            f"config key missions.max_items: plan {name} has {count} mission items, "
            f"more than {settings.max_items}"
        )
    home = waypoints[0]
    ground = float(track.terrain_m[0])
    height_m = float(home[2]) - ground  # settings.height_m, or more where the base was raised
    items = [
        _item(
            1,
            MAV_CMD_NAV_TAKEOFF,
            MAV_FRAME_GLOBAL_RELATIVE_ALT,
            [0, 0, 0, None, float(home[0]), float(home[1]), height_m],
            height_m,
            QGC_ALTITUDE_MODE_RELATIVE,
        ),
        _command(
            2,
            MAV_CMD_DO_CHANGE_SPEED,
            MAV_FRAME_MISSION,
            [SPEED_TYPE_GROUND, float(speed_ms), -1, 0, 0, 0, 0],
        ),
    ]
    for lat, lon, alt in waypoints[1:]:
        items.append(
            _item(
                len(items) + 1,
                MAV_CMD_NAV_WAYPOINT,
                MAV_FRAME_GLOBAL,
                [0, 0, 0, None, float(lat), float(lon), float(alt)],
                float(alt),
            )
        )
    if end == "land":
        lat, lon, _ = waypoints[-1]
        landing_m = float(track.terrain_m[-1])
        items.append(
            _item(
                len(items) + 1,
                MAV_CMD_NAV_LAND,
                MAV_FRAME_GLOBAL,
                [0, 0, 0, None, float(lat), float(lon), landing_m],
                landing_m,
            )
        )
    else:
        items.append(
            _command(
                len(items) + 1,
                MAV_CMD_NAV_RETURN_TO_LAUNCH,
                MAV_FRAME_GLOBAL_RELATIVE_ALT,
                [0, 0, 0, 0, 0, 0, 0],
            )
        )
    return {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": list(fences), "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": float(speed_ms),
            "firmwareType": QGC_FIRMWARE_PX4,
            "globalPlanAltitudeMode": QGC_ALTITUDE_MODE_AMSL,
            "hoverSpeed": 5,
            "items": items,
            "plannedHomePosition": [float(home[0]), float(home[1]), ground],
            "vehicleType": QGC_VEHICLE_MULTIROTOR,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }


def kml_document(name: str, routes: Sequence[tuple[str, str, np.ndarray]]) -> str:
    """A KML document with one LineString placemark per (name, description, waypoints)
    route; waypoints (lat, lon, altitude) with absolute altitudes (m AMSL)."""
    placemarks = []
    for title, description, waypoints in routes:
        coords = " ".join(f"{lon:.7f},{lat:.7f},{alt:.1f}" for lat, lon, alt in waypoints)
        placemarks.append(
            f"<Placemark><name>{escape(title)}</name><description>{escape(description)}"
            "</description><LineString><altitudeMode>absolute</altitudeMode>"
            f"<coordinates>{coords}</coordinates></LineString></Placemark>"
        )
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n<kml xmlns="http://www.opengis.net/kml/2.2">'
        f"<Document><name>{escape(name)}</name>" + "".join(placemarks) + "</Document></kml>\n"
    )


class PlanBuilder:
    """Builds the flight plans of routes on one field: ``settings`` (config ``missions``),
    the no-fly ``zones`` (:func:`dronego.data.no_fly.read_no_fly`, or None) as every plan's
    geoFence. Used by the walk's and planner's exports and by the campaign alike."""

    def __init__(self, field: Field, settings: MissionSettings, zones: Any = None) -> None:
        self.field = field
        self.settings = settings
        self.fences = fence_polygons(zones)

    def track(self, route: np.ndarray) -> FlightTrack:
        """The flight track of ``route`` (flat cells, base first and last)."""
        return flight_track(self.field, route, self.settings)

    def plan(
        self, name: str, route: np.ndarray, speed_ms: float, route_m: float, end: str = "rtl"
    ) -> tuple[dict[str, Any], FlightTrack, dict[str, Any]]:
        """The plan ``name`` (file name without .plan) of ``route`` flown at ``speed_ms``
        (m/s; the route's own length ``route_m``, m) and ending with ``end`` (:func:`qgc_plan`:
        return to launch, or land at the route's last cell): the QGroundControl plan, its track
        and its row of plans.csv (:data:`PLAN_FACTS`, with ``plan``, the file name)."""
        _check_end(end)
        track = self.track(route)
        plan, facts = self.track_plan(name, track, speed_ms, route_m, end)
        return plan, track, facts

    def track_plan(
        self, name: str, track: FlightTrack, speed_ms: float, route_m: float, end: str = "rtl"
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        """The plan ``name`` of a flight track made already (:meth:`track`; a delivery's
        way back flies its way out's track reversed) and its row of plans.csv, as
        :meth:`plan`."""
        plan = qgc_plan(name, track, self.settings, speed_ms, self.fences, end)
        facts = {
            "plan": f"{name}.plan",
            "items": len(plan["mission"]["items"]),
            "waypoints": len(track.cells),
            "cells": track.route_cells,
            "speed_ms": float(speed_ms),
            "length_m": track.length_m,
            "airborne_min": track.length_m / float(speed_ms) / 60.0,
            "route_m": float(route_m),
            "min_clearance_m": track.min_clearance_m,
            "fenced_zones": len(self.fences),
        }
        return plan, facts


def mission_plans(
    builder: PlanBuilder,
    chosen: Any,
    walks: Any,
    drone: str,
    drone_speed_kmh: float,
    experiment: str,
) -> tuple[dict[str, dict[str, Any]], list[dict[str, Any]], str, list[dict[str, Any]]]:
    """The flight plans of one experiment's fleet routes: one QGroundControl plan per sortie.

    ``chosen``: ``results/combine/<experiment>/fleet_routes.csv`` (base, order, walker,
    coverage); ``walks``: the walkers with routes, indexed by (base, walker); ``drone`` the
    reconnaissance drone (``drone_speed_kmh``; its plans fly at
    :meth:`MissionSettings.speed_ms`). Returns the plans by file name
    (``base_<b>_sortie_<order>.plan``), one record per sortie (with a 3-D LineString
    ``geometry`` of the track, lon/lat/altitude AMSL), the KML document of them all and the
    rows of plans.csv."""
    from shapely.geometry import LineString

    settings = builder.settings
    speed_ms = settings.speed_ms(drone_speed_kmh)
    plans, rows, kml_routes, table = {}, [], [], []
    for r in chosen.itertuples():
        walk = walks.loc[(r.base, r.walker)]
        name = f"base_{r.base}_sortie_{r.order}"
        plan, track, facts = builder.plan(name, walk["route"], speed_ms, walk["distance_m"])
        plans[facts["plan"]] = plan
        points = track_waypoints(track)
        description = (
            f"experiment {experiment}, base {r.base}, sortie {r.order}, walker {r.walker}, "
            f"drone {drone}, {walk['distance_m'] / 1000:.2f} km, coverage {r.coverage:.2f}, "
            f"{settings.height_m:g} m above ground at {speed_ms:.1f} m/s"
        )
        kml_routes.append((name, description, points))
        table.append({"plan": facts.pop("plan"), "base": r.base, "sortie": r.order, **facts})
        rows.append(
            {
                "experiment": experiment,
                "base": r.base,
                "sortie": r.order,
                "walker": r.walker,
                "drone": drone,
                "distance_m": float(walk["distance_m"]),
                "coverage": r.coverage,
                "waypoints": len(points),
                "height_m": settings.height_m,
                "speed_ms": speed_ms,
                "plan": f"{name}.plan",
                "geometry": LineString([(lon, lat, alt) for lat, lon, alt in points]),
            }
        )
    return plans, rows, kml_document(f"DroneGo {experiment} fleet routes", kml_routes), table
