"""Flight-tool exports of chosen routes: KML and QGroundControl mission plans (.plan JSON).

Drones fly at a constant height above ground: each waypoint's altitude is the field's
elevation of its cell plus the configured height, written as absolute altitude above mean
sea level (MAVLink frame MAV_FRAME_GLOBAL, QGroundControl altitude mode "AMSL").
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
from pyproj import Transformer

from dronego.data.field import Field

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_TAKEOFF = 22
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
QGC_ALTITUDE_MODE_RELATIVE = 1
QGC_ALTITUDE_MODE_AMSL = 2
QGC_FIRMWARE_PX4 = 12
QGC_VEHICLE_MULTIROTOR = 2


@functools.lru_cache(maxsize=8)
def _to_lonlat(crs: str) -> Transformer:
    """The transformer from a grid CRS to EPSG:4326 (lon, lat), made once per CRS: making one
    takes longer than transforming a route."""
    return Transformer.from_crs(crs, "EPSG:4326", always_xy=True)


def route_waypoints(field: Field, cells: np.ndarray, height_m: float) -> np.ndarray:
    """(lat, lon, altitude AMSL in m) of every cell centre of a route (flat cell indices)."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), field.grid.width)
    t = field.grid.transform
    xs = t.c + (cols + 0.5) * t.a
    ys = t.f + (rows + 0.5) * t.e
    lon, lat = _to_lonlat(str(field.grid.crs)).transform(xs, ys)
    altitude = field.elevation[rows, cols].astype(float) + height_m
    return np.column_stack([lat, lon, altitude])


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
        "autoContinue": True,
        "command": command,
        "doJumpId": jump_id,
        "frame": frame,
        "params": params,
        "type": "SimpleItem",
    }


def qgc_plan(waypoints: np.ndarray, height_m: float, cruise_speed_ms: float) -> dict[str, Any]:
    """A QGroundControl plan: take off at the first waypoint (the base) to ``height_m``, fly
    every waypoint at its AMSL altitude, return to launch."""
    home = waypoints[0]
    items = [
        _item(
            1,
            MAV_CMD_NAV_TAKEOFF,
            MAV_FRAME_GLOBAL_RELATIVE_ALT,
            [0, 0, 0, None, float(home[0]), float(home[1]), float(height_m)],
            float(height_m),
            QGC_ALTITUDE_MODE_RELATIVE,
        )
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
    rtl = {
        "autoContinue": True,
        "command": MAV_CMD_NAV_RETURN_TO_LAUNCH,
        "doJumpId": len(items) + 1,
        "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
        "params": [0, 0, 0, 0, 0, 0, 0],
        "type": "SimpleItem",
    }
    items.append(rtl)
    return {
        "fileType": "Plan",
        "geoFence": {"circles": [], "polygons": [], "version": 2},
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": float(cruise_speed_ms),
            "firmwareType": QGC_FIRMWARE_PX4,
            "globalPlanAltitudeMode": QGC_ALTITUDE_MODE_AMSL,
            "hoverSpeed": 5,
            "items": items,
            "plannedHomePosition": [float(home[0]), float(home[1]), float(home[2] - height_m)],
            "vehicleType": QGC_VEHICLE_MULTIROTOR,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    }


def kml_document(name: str, routes: Sequence[tuple[str, str, np.ndarray]]) -> str:
    """A KML document with one LineString placemark per (name, description, waypoints)
    route; altitudes absolute (m AMSL)."""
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


def mission_plans(
    field: Field,
    chosen: Any,
    walks: Any,
    drone: str,
    cruise_speed_ms: float,
    height_m: float,
    experiment: str,
) -> tuple[dict[str, dict[str, Any]], list[dict[str, Any]], str]:
    """The flight plans of one experiment's fleet routes: one QGroundControl plan per sortie.

    ``chosen``: ``results/combine/<experiment>/fleet_routes.csv`` (base, order, walker,
    coverage); ``walks``: the walkers with routes, indexed by (base, walker); ``drone`` the
    reconnaissance drone flying at ``cruise_speed_ms`` and ``height_m`` above ground. Returns
    the plans by file name (``base_<b>_sortie_<order>.plan``), one record per sortie (with a
    3-D LineString ``geometry``, lon/lat/altitude AMSL) and the KML document of them all.
    """
    from shapely.geometry import LineString

    plans, rows, kml_routes = {}, [], []
    for r in chosen.itertuples():
        walk = walks.loc[(r.base, r.walker)]
        points = route_waypoints(field, walk["route"], height_m)
        name = f"base_{r.base}_sortie_{r.order}"
        plans[f"{name}.plan"] = qgc_plan(points, height_m, cruise_speed_ms)
        description = (
            f"experiment {experiment}, base {r.base}, sortie {r.order}, walker {r.walker}, "
            f"drone {drone}, {walk['distance_m'] / 1000:.2f} km, coverage {r.coverage:.2f}, "
            f"{height_m:g} m above ground"
        )
        kml_routes.append((name, description, points))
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
                "height_m": height_m,
                "plan": f"{name}.plan",
                "geometry": LineString([(lon, lat, alt) for lat, lon, alt in points]),
            }
        )
    return plans, rows, kml_document(f"DroneGo {experiment} fleet routes", kml_routes)
