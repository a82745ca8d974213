"""Paths as flown (docs/model.md section 13): the shortest path from a cell to a destination
that stays out of every no-fly zone, flown at ``missions.height_m`` over the terrain with
``missions.min_clearance_m`` kept along every leg, and its 3-D length (m).

The 2-D path is a polyline through cell centres. Without a zone on the way it is the straight
line. Otherwise it is the shortest K8 path over the cells outside every zone (Dijkstra from the
destination, scipy), pulled tight: from each kept vertex the path runs straight to the furthest
later cell of the K8 path that a straight leg reaches without crossing a zone cell.

Each straight leg of the polyline is then flown as in :mod:`dronego.export.legs`: waypoints on
the leg at terrain + height, kept where a longer straight segment would dip below
``min_clearance_m`` above the terrain or stray more than ``altitude_tolerance_m`` from terrain +
height at a point where the leg enters or leaves a cell; a segment that still dips below the
clearance (a climb between two neighbouring waypoints) lifts both its ends. The segment test is
exact and linear in the leg's length: the slopes that keep every point within its band form an
interval, narrowed point by point (a segment fits when its own slope lies in it).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy import sparse
from scipy.sparse.csgraph import dijkstra

from dronego.data.field import Field
from dronego.errors import InputDataError
from dronego.export.flight import FlightTrack, MissionSettings, lonlat_of
from dronego.export.legs import leg_cells

#: K8 steps (row, column) of the zone-avoiding graph.
_STEPS = ((0, 1), (1, 0), (1, 1), (1, -1))


@njit(cache=True)
def _straight_cells(r0, c0, r1, c1, width, cells, t0, t1):
    """The cells the leg between two cell centres crosses (:func:`leg_cells`), or the one
    cell when both ends are the same."""
    if r0 == r1 and c0 == c1:
        cells[0] = r0 * width + c0
        t0[0] = 0.0
        t1[0] = 1.0
        return 1
    return leg_cells(r0, c0, r1, c1, width, cells, t0, t1)


@njit(cache=True)
def _leg_points(r0, c0, r1, c1, width):
    """The crossing points of the straight leg from the centre of cell (r0, c0) to that of
    (r1, c1): the share of the leg (0 to 1) where it enters and where it leaves each cell it
    crosses, with that cell (flat), in order; and the cells crossed with their passages."""
    size = abs(r1 - r0) + abs(c1 - c0) + 1
    cells = np.empty(size, np.int64)
    t0 = np.empty(size)
    t1 = np.empty(size)
    n = _straight_cells(r0, c0, r1, c1, width, cells, t0, t1)
    share = np.empty(2 * n)
    cell = np.empty(2 * n, np.int64)
    for k in range(n):
        share[2 * k] = t0[k]
        share[2 * k + 1] = t1[k]
        cell[2 * k] = cells[k]
        cell[2 * k + 1] = cells[k]
    return share, cell, cells[:n], t0[:n], t1[:n]


@njit(cache=True)
def _leg_track(r0, c0, r1, c1, width, elevation, height, clearance, tolerance):
    """Waypoints of the straight leg from the centre of cell (r0, c0) to that of (r1, c1): rows
    (share of the leg, cell). Candidates are the start, the middle of each inner cell passage
    and the end, each at its cell's terrain + ``height``; from each waypoint the next is the
    furthest candidate whose straight segment keeps every crossing point after it within
    [terrain + max(clearance, height - tolerance), terrain + height + tolerance]."""
    share, cell, cells, t0, t1 = _leg_points(r0, c0, r1, c1, width)
    n = len(cells)
    length = np.hypot(r1 - r0, c1 - c0)
    m = n + 1
    cand_t = np.empty(m)
    cand_cell = np.empty(m, np.int64)
    cand_t[0] = 0.0
    cand_cell[0] = cells[0]
    for k in range(1, n):
        cand_t[k] = 0.5 * (t0[k] + t1[k])
        cand_cell[k] = cells[k]
    cand_t[n] = 1.0
    cand_cell[n] = cells[n - 1]
    low_gap = max(clearance, height - tolerance)
    out = np.empty((m, 2))
    out[0, 0] = 0.0
    out[0, 1] = cand_cell[0]
    kept = 1
    i = 0
    first = 0  # the first crossing point after candidate i (advanced with i)
    while i < m - 1:
        zi = elevation[cand_cell[i]] + height
        si = cand_t[i] * length
        lo = -np.inf
        hi = np.inf
        best = i + 1
        while first < len(share) and share[first] <= cand_t[i] + 1e-12:
            first += 1
        p = first
        for j in range(i + 1, m):
            while p < len(share) and share[p] <= cand_t[j] + 1e-12:
                d = share[p] * length - si
                ground = elevation[cell[p]]
                lo = max(lo, (ground + low_gap - zi) / d)
                hi = min(hi, (ground + height + tolerance - zi) / d)
                p += 1
            if lo > hi + 1e-12:
                break
            slope = (elevation[cand_cell[j]] + height - zi) / (cand_t[j] * length - si)
            if lo - 1e-12 <= slope <= hi + 1e-12:
                best = j
        out[kept, 0] = cand_t[best]
        out[kept, 1] = cand_cell[best]
        kept += 1
        i = best
    return out[:kept]


@njit(cache=True)
def _polyline_track(vertices, width, elevation, height, clearance, tolerance):
    """Waypoints of the polyline through the centres of the flat cells ``vertices``: rows
    (row, col in grid units, cell, altitude m AMSL), and the lowest height above the terrain
    (m) along the legs after the lifts."""
    total = 1
    for v in range(len(vertices) - 1):
        r0, c0 = divmod(vertices[v], width)
        r1, c1 = divmod(vertices[v + 1], width)
        total += abs(r1 - r0) + abs(c1 - c0) + 2
    out = np.empty((total, 4))
    leg_of = np.zeros(total, np.int64)
    at = np.zeros(total)
    r0, c0 = divmod(vertices[0], width)
    out[0, 0] = r0 + 0.5
    out[0, 1] = c0 + 0.5
    out[0, 2] = vertices[0]
    out[0, 3] = elevation[vertices[0]] + height
    count = 1
    for v in range(len(vertices) - 1):
        r0, c0 = divmod(vertices[v], width)
        r1, c1 = divmod(vertices[v + 1], width)
        if r0 == r1 and c0 == c1:
            continue
        leg = _leg_track(r0, c0, r1, c1, width, elevation, height, clearance, tolerance)
        for k in range(1, len(leg)):
            t = leg[k, 0]
            cell = int(leg[k, 1])
            out[count, 0] = r0 + 0.5 + t * (r1 - r0)
            out[count, 1] = c0 + 0.5 + t * (c1 - c0)
            out[count, 2] = cell
            out[count, 3] = elevation[cell] + height
            leg_of[count] = v
            at[count] = t
            count += 1
    out = out[:count]
    # Lift each segment that dips below the clearance by its shortfall at both ends (raising a
    # waypoint only lifts its other segment), then measure once all lifts are made. Each leg's
    # crossing points are made once per pass and walked with one pointer.
    lowest = np.inf
    for measure in range(2):
        w = 0
        while w < count - 1:
            v = leg_of[w + 1]
            r0, c0 = divmod(vertices[v], width)
            r1, c1 = divmod(vertices[v + 1], width)
            share, cell, _, _, _ = _leg_points(r0, c0, r1, c1, width)
            p = 0
            while w < count - 1 and leg_of[w + 1] == v:
                ta = at[w] if leg_of[w] == v else 0.0
                tb = at[w + 1]
                za = out[w, 3]
                zb = out[w + 1, 3]
                while p < len(share) and share[p] < ta - 1e-12:
                    p += 1
                low = np.inf
                q = p
                while q < len(share) and share[q] <= tb + 1e-12:
                    z = za + (zb - za) * (share[q] - ta) / (tb - ta)
                    low = min(low, z - elevation[cell[q]])
                    q += 1
                if measure == 1:
                    lowest = min(lowest, low)
                elif low < clearance:
                    lift = clearance - low + 1e-6
                    out[w, 3] += lift
                    out[w + 1, 3] += lift
                w += 1
    if count == 1:
        lowest = height
    return out, lowest


@njit(cache=True)
def _track_length(points, cell_m):
    """The 3-D length (m) of waypoints (rows: row, col in grid units, cell, altitude m)."""
    total = 0.0
    for w in range(len(points) - 1):
        dy = (points[w + 1, 0] - points[w, 0]) * cell_m
        dx = (points[w + 1, 1] - points[w, 1]) * cell_m
        dz = points[w + 1, 3] - points[w, 3]
        total += np.sqrt(dx * dx + dy * dy + dz * dz)
    return total


@njit(cache=True)
def _straight_lengths(starts, destination, width, elevation, no_fly, height, clear_m, tol, cell_m):
    """The 3-D length (m) of the straight track from each of ``starts`` to ``destination``
    and whether the straight leg is clear of the zones (where it is not, the length is NaN)."""
    out = np.full(len(starts), np.nan)
    clear = np.zeros(len(starts), np.bool_)
    ends = np.empty(2, np.int64)
    for i in range(len(starts)):
        if not _visible(starts[i], destination, width, no_fly):
            continue
        clear[i] = True
        ends[0] = starts[i]
        ends[1] = destination
        points, _ = _polyline_track(ends, width, elevation, height, clear_m, tol)
        out[i] = _track_length(points, cell_m)
    return out, clear


@njit(cache=True)
def _visible(a, b, width, no_fly):
    """Whether the straight leg between the centres of flat cells ``a`` and ``b`` crosses no
    no-fly cell."""
    r0, c0 = divmod(a, width)
    r1, c1 = divmod(b, width)
    size = abs(r1 - r0) + abs(c1 - c0) + 1
    cells = np.empty(size, np.int64)
    t0 = np.empty(size)
    t1 = np.empty(size)
    n = _straight_cells(r0, c0, r1, c1, width, cells, t0, t1)
    for k in range(n):
        if no_fly[cells[k]] != 0:
            return False
    return True


@njit(cache=True)
def _pull_tight(path, width, no_fly):
    """The vertices (flat cells) of the K8 ``path`` pulled tight: from each kept vertex, the
    furthest later cell of the path that a straight leg reaches without crossing a zone."""
    n = len(path)
    keep = np.empty(n, np.int64)
    keep[0] = path[0]
    kept = 1
    i = 0
    while i < n - 1:
        j = n - 1
        while j > i + 1 and not _visible(path[i], path[j], width, no_fly):
            j -= 1
        keep[kept] = path[j]
        kept += 1
        i = j
    return keep[:kept]


def zone_predecessors(no_fly: np.ndarray, destination: int) -> np.ndarray:
    """Predecessors (flat cells; -9999 where none) of the shortest K8 paths over the cells
    outside every zone (``no_fly`` 0) to the flat cell ``destination``, with step lengths 1
    and sqrt(2) cells (scipy's Dijkstra from the destination)."""
    rows, cols = no_fly.shape
    free = no_fly.ravel() == 0
    index = np.arange(rows * cols).reshape(rows, cols)
    heads, tails, weights = [], [], []
    for dr, dc in _STEPS:
        r_lo, r_hi = 0, rows - dr
        c_lo, c_hi = max(0, -dc), cols - max(0, dc)
        a = index[r_lo:r_hi, c_lo:c_hi].ravel()
        b = index[r_lo + dr : r_hi + dr, c_lo + dc : c_hi + dc].ravel()
        ok = free[a] & free[b]
        heads.append(a[ok])
        tails.append(b[ok])
        weights.append(np.full(int(ok.sum()), float(np.hypot(dr, dc))))
    head = np.concatenate(heads)
    tail = np.concatenate(tails)
    weight = np.concatenate(weights)
    graph = sparse.csr_matrix((weight, (head, tail)), shape=(rows * cols, rows * cols))
    _, pred = dijkstra(graph, directed=False, indices=int(destination), return_predecessors=True)
    return pred


@dataclass
class FlownPaths:
    """Paths as flown from any cell of ``field`` to one destination cell (flat index
    ``destination``) under ``settings`` (config ``missions``)."""

    field: Field
    destination: int
    settings: MissionSettings

    def __post_init__(self) -> None:
        self.width = self.field.grid.width
        self.no_fly = np.ascontiguousarray(self.field.no_fly, dtype=np.uint8).ravel()
        self.elevation = np.ascontiguousarray(self.field.elevation, dtype=np.float64).ravel()
        self._pred: np.ndarray | None = None
        self.detours = 0
        if self.no_fly[self.destination]:
            raise InputDataError(
                f"destination cell {divmod(self.destination, self.width)} lies in a no-fly zone"
            )

    @property
    def predecessors(self) -> np.ndarray:
        """The zone-avoiding K8 predecessors to the destination (computed once)."""
        if self._pred is None:
            self._pred = zone_predecessors(self.field.no_fly, self.destination)
        return self._pred

    def vertices(self, start: int) -> np.ndarray:
        """The polyline's vertices (flat cells) from ``start`` to the destination: the two
        ends when the straight leg crosses no zone, else the zone-avoiding path pulled tight.
        An InputDataError when no path leaves ``start`` or reaches the destination."""
        start = int(start)
        if start == self.destination:
            return np.array([start, start], dtype=np.int64)
        if _visible(start, self.destination, self.width, self.no_fly):
            return np.array([start, self.destination], dtype=np.int64)
        pred = self.predecessors
        if pred[start] < 0:
            raise InputDataError(
                f"no path outside the no-fly zones from cell {divmod(start, self.width)} to "
                f"the destination cell {divmod(self.destination, self.width)}: a zone closes "
                "it in"
            )
        path = [start]
        while path[-1] != self.destination:
            path.append(int(pred[path[-1]]))
        return _pull_tight(np.asarray(path, dtype=np.int64), self.width, self.no_fly)

    def track(self, start: int, reverse: bool = False) -> FlightTrack:
        """The flight track from ``start`` to the destination (``reverse``: back from the
        destination to ``start``), as :func:`dronego.export.flight.flight_track` gives it
        for a route: waypoints, AMSL altitudes, 3-D length (m), lowest clearance (m)."""
        vertices = self.vertices(start)
        if reverse:
            vertices = vertices[::-1].copy()
        return polyline_track(self.field, vertices, self.settings)

    def route(self, start: int) -> np.ndarray:
        """The cells the path from ``start`` to the destination crosses, in order (a route
        of flat cells, start first, destination last)."""
        return polyline_cells(self.vertices(start), self.width)

    def lengths_km(self, starts: np.ndarray) -> np.ndarray:
        """The 3-D length (km) of the path as flown from each flat cell of ``starts`` (the
        straight ones in one compiled pass, those round a zone one by one)."""
        starts = np.ascontiguousarray(starts, dtype=np.int64).ravel()
        settings = self.settings
        out, straight = _straight_lengths(
            starts,
            self.destination,
            self.width,
            self.elevation,
            self.no_fly,
            float(settings.height_m),
            float(settings.min_clearance_m),
            float(settings.altitude_tolerance_m),
            self.field.grid.cell_size,
        )
        self.detours = int((~straight).sum())
        for i in np.flatnonzero(~straight):
            out[i] = self.track(int(starts[i])).length_m
        return out / 1000.0


def polyline_cells(vertices: np.ndarray, width: int) -> np.ndarray:
    """The flat cells the legs between the centres of ``vertices`` cross, in order, each
    once where two legs meet."""
    out: list[int] = []
    for a, b in itertools.pairwise(vertices):
        r0, c0 = divmod(int(a), width)
        r1, c1 = divmod(int(b), width)
        size = abs(r1 - r0) + abs(c1 - c0) + 1
        cells = np.empty(size, np.int64)
        t0 = np.empty(size)
        t1 = np.empty(size)
        n = _straight_cells(r0, c0, r1, c1, width, cells, t0, t1)
        part = cells[:n].tolist()
        out.extend(part if not out else part[1:])
    return np.asarray(out, dtype=np.int64)


def polyline_track(field: Field, vertices: np.ndarray, settings: MissionSettings) -> FlightTrack:
    """The flight track of the polyline through the centres of the flat cells ``vertices``
    (module docstring), in the fields of :class:`~dronego.export.flight.FlightTrack`."""
    width = field.grid.width
    elevation = np.ascontiguousarray(field.elevation, dtype=np.float64).ravel()
    points, lowest = _polyline_track(
        np.ascontiguousarray(vertices, dtype=np.int64),
        width,
        elevation,
        float(settings.height_m),
        float(settings.min_clearance_m),
        float(settings.altitude_tolerance_m),
    )
    t = field.grid.transform
    xy = np.column_stack([t.c + points[:, 1] * t.a, t.f + points[:, 0] * t.e])
    altitude = points[:, 3].copy()
    cells = points[:, 2].astype(np.int64)
    legs = np.sqrt((np.diff(xy, axis=0) ** 2).sum(axis=1) + np.diff(altitude) ** 2)
    return FlightTrack(
        cells,
        xy,
        altitude,
        float(legs.sum()),
        float(lowest),
        lonlat_of(field, xy),
        len(polyline_cells(vertices, width)),
        elevation[cells],
    )
