"""Flight-tool exports of chosen routes: KML and QGroundControl mission plans (.plan JSON).

Drones fly at a constant height above ground: each waypoint's altitude is the field's
elevation of its cell plus the configured height, written as absolute altitude above mean
sea level (MAVLink frame MAV_FRAME_GLOBAL, QGroundControl altitude mode "AMSL").
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
from pyproj import Transformer

from dronego.field import Field

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_TAKEOFF = 22
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
QGC_ALTITUDE_MODE_RELATIVE = 1
QGC_ALTITUDE_MODE_AMSL = 2
QGC_FIRMWARE_PX4 = 12
QGC_VEHICLE_MULTIROTOR = 2


def route_waypoints(field: Field, cells: np.ndarray, height_m: float) -> np.ndarray:
    """(lat, lon, altitude AMSL in m) of every cell centre of a route (flat cell indices)."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), field.grid.width)
    t = field.grid.transform
    xs = t.c + (cols + 0.5) * t.a
    ys = t.f + (rows + 0.5) * t.e
    lon, lat = Transformer.from_crs(field.grid.crs, "EPSG:4326", always_xy=True).transform(xs, ys)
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
