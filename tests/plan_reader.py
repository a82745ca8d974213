"""An independent reader and checker of QGroundControl flight plans, for the tests.

:class:`MavsdkReader` loads a ``.plan`` file with MAVSDK's own QGroundControl importer (the
library a ground station would upload it with), not with DroneGo's code. :func:`check_flight`
judges the mission it read on the field with this module's own geometry: it samples every leg
every metre on the field's elevation (the terrain under a point is the elevation of the cell
it lies in), and uses shapely for which cells the legs fly over. Nothing here imports
:mod:`dronego.export`.
"""

from __future__ import annotations

import itertools
import math
import socket
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from pyproj import Transformer
from shapely.geometry import LineString

MAV_CMD_NAV_WAYPOINT = 16
MAV_CMD_NAV_RETURN_TO_LAUNCH = 20
MAV_CMD_NAV_LAND = 21
MAV_CMD_NAV_TAKEOFF = 22
MAV_CMD_DO_CHANGE_SPEED = 178
MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION = 5002
MAV_FRAME_GLOBAL = 0
MAV_FRAME_GLOBAL_RELATIVE_ALT = 3
#: A plan's coordinates are rounded to 1e-7 degree (about 1 cm): a diagonal move through a
#: cell corner may seem to clip the two other cells by that much. Entering a cell is more.
CORNER_M = 0.05


@dataclass(frozen=True)
class Item:
    """One mission item as MAVLink carries it (lat, lon in degrees; z in metres)."""

    command: int
    frame: int
    param1: float
    param2: float
    param3: float
    lat: float
    lon: float
    z: float


@dataclass(frozen=True)
class ReadPlan:
    """A plan as read back: its mission items and its exclusion polygons ([(lat, lon)...])."""

    items: list[Item]
    exclusions: list[list[tuple[float, float]]]


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class MavsdkReader:
    """MAVSDK's QGroundControl importer. It needs a connected system: an autopilot instance
    and a ground-station instance of MAVSDK joined over loopback UDP (no vehicle, no server)."""

    def __init__(self) -> None:
        from mavsdk import ComponentType, Configuration, Mavsdk
        from mavsdk.plugins.mission_raw.mission_raw import MissionRaw

        port = _free_port()
        self._autopilot = Mavsdk(Configuration.create_with_component_type(ComponentType.AUTOPILOT))
        self._autopilot.add_any_connection(f"udpout://127.0.0.1:{port}")
        self._gcs = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
        self._gcs.add_any_connection(f"udpin://127.0.0.1:{port}")
        system = self._gcs.first_autopilot(10.0)
        if system is None:
            raise RuntimeError("MAVSDK: no autopilot appeared on the loopback link")
        self._mission = MissionRaw(system)

    def close(self) -> None:
        """Let go of MAVSDK's objects in the order it needs: the plugin (which holds the
        system), then the ground station, then the autopilot. Left to the garbage collector
        (as when a failed test's traceback keeps the reader alive), they may go in another
        order, and MAVSDK aborts the process."""
        for name in ("_mission", "_gcs", "_autopilot"):
            if hasattr(self, name):
                delattr(self, name)

    def read(self, path: str | Path) -> ReadPlan:
        """The mission and geofence of the ``.plan`` file ``path``."""
        data = self._mission.import_qgroundcontrol_mission(str(path))
        items = [
            Item(
                int(m.command),
                int(m.frame),
                float(m.param1),
                float(m.param2),
                float(m.param3),
                m.x / 1e7,
                m.y / 1e7,
                float(m.z),
            )
            for m in data.mission_items
        ]
        exclusions, ring = [], []
        for m in data.geofence_items:
            assert m.command == MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION, m
            ring.append((m.x / 1e7, m.y / 1e7))
            if len(ring) == int(m.param1):
                exclusions.append(ring)
                ring = []
        assert not ring, "a fence polygon with fewer vertices than announced"
        return ReadPlan(items, exclusions)


def json_plan(plan: dict) -> ReadPlan:
    """A plan's JSON (QGroundControl format) as a :class:`ReadPlan`, for tests of plans
    written by the workflow (MAVSDK's reader would read the same)."""
    items = []
    for item in plan["mission"]["items"]:
        p = [0.0 if v is None else float(v) for v in item["params"]]
        items.append(Item(item["command"], item["frame"], p[0], p[1], p[2], p[4], p[5], p[6]))
    exclusions = [
        [(float(lat), float(lon)) for lat, lon in polygon["polygon"]]
        for polygon in plan["geoFence"]["polygons"]
        if not polygon["inclusion"]
    ]
    return ReadPlan(items, exclusions)


def credited_cells(field, route) -> set[tuple[int, int]]:
    """The (row, col) cells a route is credited with: every cell it visits and the middle
    cell of each two-cell move."""
    cells = [divmod(int(c), field.grid.width) for c in route]
    credited = set(cells)
    for (r0, c0), (r1, c1) in itertools.pairwise(cells):
        if abs(r1 - r0) == 2 or abs(c1 - c0) == 2:
            credited.add(((r0 + r1) // 2, (c0 + c1) // 2))
    return credited


def _terrain(field, x, y) -> tuple[np.ndarray, np.ndarray]:
    """The terrain (m) under points (x, y in the field's CRS): the elevation of the cell each
    lies in; a point within :data:`CORNER_M` of a cell's border lies on the border, and gets
    the lowest cell touching it there (a leg through a cell corner does not fly over the two
    other cells). Also whether each point is such a border point."""
    t = field.grid.transform
    size = float(t.a)
    elevation = field.elevation.astype(float)
    lowest = np.full(len(x), np.inf)
    cells = []
    for ex in (-CORNER_M, CORNER_M):
        for ey in (-CORNER_M, CORNER_M):
            rows = np.clip(np.floor((t.f - y - ey) / size).astype(int), 0, field.grid.height - 1)
            cols = np.clip(np.floor((x + ex - t.c) / size).astype(int), 0, field.grid.width - 1)
            lowest = np.minimum(lowest, elevation[rows, cols])
            cells.append(rows * field.grid.width + cols)
    border = np.any(np.array(cells) != cells[0], axis=0)
    return lowest, border


@dataclass(frozen=True)
class Flight:
    """What :func:`check_flight` measured: the legs' 3-D length (m), the lowest height above
    the terrain along them (m), the waypoints (x, y, altitude AMSL; field CRS, m) and the
    speed set (m/s)."""

    length_m: float
    min_clearance_m: float
    waypoints: np.ndarray
    speed_ms: float


def check_flight(
    read: ReadPlan,
    field,
    route,
    height_m: float = 50.0,
    min_clearance_m: float = 30.0,
    tolerance_m: float = 15.0,
    speed_ms: float | None = None,
    max_items: int = 500,
    step_m: float = 1.0,
    end: str = "rtl",
) -> Flight:
    """Check a plan read back against the route (flat cells, base first and last) it flies on
    ``field``: take-off at the base, exactly one ground-speed item (``speed_ms`` when given),
    then waypoints (AMSL) ending at the route's last cell (the base) and a return to launch
    (``end="rtl"``), or a landing within a metre of the last waypoint's position
    (``end="land"``: a delivery leg, whose route ends away from where it took off); at most
    ``max_items`` items; every waypoint at least ``height_m`` above its cell's terrain;
    along every leg,
    sampled each ``step_m`` metres, at least ``min_clearance_m`` above the terrain (and within
    ``tolerance_m`` of terrain + height on a leg longer than a move between two waypoints at
    terrain + height);
    the legs fly over (for a positive length) every cell the route is credited with and enter
    (for more than :data:`CORNER_M`) no no-fly cell, nor any sea cell the route does not fly
    over."""
    items = read.items
    assert len(items) <= max_items
    assert (
        items[0].command == MAV_CMD_NAV_TAKEOFF and items[0].frame == MAV_FRAME_GLOBAL_RELATIVE_ALT
    )
    if end == "land":
        assert items[-1].command == MAV_CMD_NAV_LAND
    else:
        assert end == "rtl" and items[-1].command == MAV_CMD_NAV_RETURN_TO_LAUNCH
    speeds = [i for i in items if i.command == MAV_CMD_DO_CHANGE_SPEED]
    assert len(speeds) == 1 and speeds[0].param1 == 1 and speeds[0].param3 == -1
    assert items[1].command == MAV_CMD_DO_CHANGE_SPEED
    if speed_ms is not None:
        assert speeds[0].param2 == speed_ms
    waypoints = items[2:-1]
    assert waypoints and all(
        w.command == MAV_CMD_NAV_WAYPOINT and w.frame == MAV_FRAME_GLOBAL for w in waypoints
    )
    width = field.grid.width
    t = field.grid.transform
    size = float(t.a)
    to_xy = Transformer.from_crs("EPSG:4326", field.grid.crs, always_xy=True)
    lat = np.array([items[0].lat] + [w.lat for w in waypoints])
    lon = np.array([items[0].lon] + [w.lon for w in waypoints])
    x, y = to_xy.transform(lon, lat)
    if end == "land":
        lx, ly = to_xy.transform(items[-1].lon, items[-1].lat)
        assert math.hypot(lx - x[-1], ly - y[-1]) <= 1.0, "the landing is not at the last waypoint"
    rows = np.floor((t.f - y) / size).astype(int)
    cols = np.floor((x - t.c) / size).astype(int)
    base_row, base_col = divmod(int(route[0]), width)
    assert (rows[0], cols[0]) == (base_row, base_col)
    assert (rows[-1], cols[-1]) == divmod(int(route[-1]), width)
    elevation = field.elevation.astype(float)
    z = np.concatenate([[elevation[base_row, base_col] + items[0].z], [w.z for w in waypoints]])
    ground = elevation[rows, cols]
    assert (z >= ground + height_m - 1e-6).all()
    assert items[0].z >= height_m - 1e-6
    credited = credited_cells(field, route)
    length, lowest = 0.0, math.inf
    for k in range(len(z) - 1):
        dx, dy, dz = x[k + 1] - x[k], y[k + 1] - y[k], z[k + 1] - z[k]
        length += math.sqrt(dx * dx + dy * dy + dz * dz)
        n = max(2, math.ceil(math.hypot(dx, dy) / step_m) + 1)
        s = (np.arange(n) + 0.5) / n
        px, py, pz = x[k] + s * dx, y[k] + s * dy, z[k] + s * dz
        terrain, border = _terrain(field, px, py)
        above = pz - terrain
        lowest = min(lowest, float(above.min()), z[k] - ground[k], z[k + 1] - ground[k + 1])
        # A leg longer than any single move replaces several moves: it must keep close to
        # terrain + height (unless a waypoint of it was raised over a ridge).
        level = (
            abs(z[k] - ground[k] - height_m) < 1e-6
            and abs(z[k + 1] - ground[k + 1] - height_m) < 1e-6
        )
        if level and math.hypot(dx, dy) > 2 * size + 1e-6:
            inner = above[~border]  # on a border, which cell is under the leg is moot
            assert np.abs(inner - height_m).max() <= tolerance_m + 1e-6, (k, inner)
    assert lowest >= min_clearance_m - 1e-6, lowest
    line = LineString(np.column_stack([x, y]))
    # Which cells the legs fly over for a positive length (shapely), near the track only.
    xmin, ymin, xmax, ymax = line.bounds
    c0, c1 = int((xmin - t.c) // size) - 1, int((xmax - t.c) // size) + 1
    r0, r1 = int((t.f - ymax) // size) - 1, int((t.f - ymin) // size) + 1
    rr, cc = np.mgrid[
        max(r0, 0) : min(r1, field.grid.height - 1) + 1, max(c0, 0) : min(c1, width - 1) + 1
    ]
    rr, cc = rr.ravel(), cc.ravel()
    squares = shapely.box(
        t.c + cc * size, t.f - (rr + 1) * size, t.c + (cc + 1) * size, t.f - rr * size
    )
    inside = shapely.length(shapely.intersection(line, squares))
    crossed = set(zip(rr[inside > 1e-6].tolist(), cc[inside > 1e-6].tolist(), strict=True))
    entered = set(zip(rr[inside > CORNER_M].tolist(), cc[inside > CORNER_M].tolist(), strict=True))
    missed = credited - crossed
    assert not missed, f"cells the route is credited with but the plan misses: {sorted(missed)}"
    for r, c in entered:
        assert field.no_fly[r, c] == 0, f"the plan flies over no-fly cell {(r, c)}"
        assert field.land[r, c] == 1 or (r, c) in credited, f"the plan flies over sea {(r, c)}"
    return Flight(length, lowest, np.column_stack([x, y, z]), float(speeds[0].param2))
