"""Straight flight legs over the field grid (docs/model.md section 11): which cells a leg
crosses, whether a longer leg may replace part of a route, and the waypoint altitudes that keep
every leg clear of the terrain.

Everything here works in grid units: a cell ``(row, col)`` is the unit square
``[col, col + 1) x [row, row + 1)`` and its centre is ``(col + 0.5, row + 0.5)``. The terrain
under a point is its cell's elevation (m), so a leg's height above the terrain is exact at the
points where it enters and leaves each cell it crosses (the leg's altitude is linear in
between). A leg *crosses* a cell when it runs through the cell's square for a positive length;
touching a corner does not count.
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Parameter length (share of the leg) below which a passage through a cell is only a touch.
_TOUCH = 1e-9
#: Extra lift (m) over a leg's shortfall, so that rounding never leaves it a hair too low.
_LIFT_MARGIN = 1e-6
#: How many route cells past a leg that does not fit the greedy pass still tries: a leg can
#: fail on the lattice (cutting a corner cell) and fit again one or two cells further.
LOOKAHEAD = 8


@njit(cache=True)
def leg_cells(r0, c0, r1, c1, width, cells, t0, t1):
    """The cells the leg from the centre of cell (r0, c0) to that of (r1, c1) crosses, in
    order: their flat indices (row * ``width`` + col) in ``cells[:n]`` and the shares of the leg
    (0 at the start, 1 at the end) where it enters and leaves each in ``t0[:n]``, ``t1[:n]``.
    Returns n. The output arrays need |r1 - r0| + |c1 - c0| + 1 entries."""
    dr = r1 - r0
    dc = c1 - c0
    nr = abs(dr)
    nc = abs(dc)
    # The shares of the leg where it crosses a vertical (column) and a horizontal (row) line.
    cuts = np.empty(nr + nc + 2)
    cuts[0] = 0.0
    k = 1
    for i in range(nc):
        cuts[k] = (i + 0.5) / nc
        k += 1
    for i in range(nr):
        cuts[k] = (i + 0.5) / nr
        k += 1
    cuts[k] = 1.0
    cuts = np.sort(cuts[: k + 1])
    n = 0
    for i in range(k):
        a = cuts[i]
        b = cuts[i + 1]
        if b - a <= _TOUCH:
            continue
        m = 0.5 * (a + b)
        row = int(np.floor(r0 + 0.5 + m * dr))
        col = int(np.floor(c0 + 0.5 + m * dc))
        cells[n] = row * width + col
        t0[n] = a
        t1[n] = b
        n += 1
    return n


@njit(cache=True)
def _in_box(cell, width, box):
    """The index of flat ``cell`` in the route's bounding ``box`` (first row, first column,
    columns): a leg between two cells of a route never leaves the route's bounding box."""
    row, col = divmod(cell, width)
    return (row - box[0]) * box[2] + (col - box[1])


@njit(cache=True)
def _leg_fits(
    a,
    b,
    width,
    elevation,
    land,
    no_fly,
    box,
    credit,
    stamp,
    seen,
    seen_stamp,
    credited,
    height,
    min_clearance,
    tolerance,
    cells,
    t0,
    t1,
):
    """Whether the straight leg from the centre of flat cell ``a`` to that of ``b`` (each at
    its terrain + ``height``) may replace the sub-route between them: it keeps
    ``min_clearance`` above and within ``tolerance`` of terrain + ``height`` everywhere, crosses
    only land outside the no-fly zones (``land`` 1, ``no_fly`` 0) or cells of the sub-route
    (``credit == stamp``, indexed in the route's ``box``: :func:`_in_box`), and crosses all
    ``credited`` cells of the sub-route."""
    r0, c0 = divmod(a, width)
    r1, c1 = divmod(b, width)
    za = elevation[a] + height
    zb = elevation[b] + height
    n = leg_cells(r0, c0, r1, c1, width, cells, t0, t1)
    covered = 0
    for i in range(n):
        c = cells[i]
        k = _in_box(c, width, box)
        own = credit[k] == stamp
        if not own and (land[c] != 1 or no_fly[c] != 0):
            return False
        for t in (t0[i], t1[i]):
            above = za + t * (zb - za) - elevation[c]
            if above < min_clearance or abs(above - height) > tolerance:
                return False
        if own and seen[k] != seen_stamp:
            seen[k] = seen_stamp
            covered += 1
    return covered == credited


@njit(cache=True)
def simplify_route(route, width, elevation, land, no_fly, height, min_clearance, tolerance):
    """The positions in ``route`` (flat cells, base first and last) of the waypoints kept:
    greedily, each leg runs to the furthest cell along the route that a straight leg fits
    (:func:`_leg_fits`), looking up to :data:`LOOKAHEAD` cells past a leg that does not; the
    route's own moves always fit. ``elevation`` (m), ``land`` and ``no_fly`` (1 on land, on a
    no-fly cell) are the field's bands, flat. A two-cell move credits its middle cell, which
    the straight leg must cross as well."""
    n = len(route)
    if n == 0:
        return np.empty(0, np.int64)
    rows = route // width
    cols = route % width
    box = np.array([rows.min(), cols.min(), cols.max() - cols.min() + 1])
    cells_in_box = (rows.max() - rows.min() + 1) * box[2]
    credit = np.zeros(cells_in_box, np.int64)
    seen = np.zeros(cells_in_box, np.int64)
    size = (rows.max() - rows.min() + 1) + box[2] + 2
    cells = np.empty(size, np.int64)
    t0 = np.empty(size)
    t1 = np.empty(size)
    keep = np.empty(n, np.int64)
    keep[0] = 0
    kept = 1
    stamp = 0
    seen_stamp = 0
    i = 0
    while i < n - 1:
        stamp += 1
        credited = 0
        k = _in_box(route[i], width, box)
        if credit[k] != stamp:
            credit[k] = stamp
            credited += 1
        best = i + 1
        misses = 0
        j = i
        while j < n - 1 and misses <= LOOKAHEAD:
            nxt = route[j + 1]
            r0, c0 = divmod(route[j], width)
            r1, c1 = divmod(nxt, width)
            if abs(r1 - r0) == 2 or abs(c1 - c0) == 2:
                k = _in_box((route[j] + nxt) // 2, width, box)
                if credit[k] != stamp:
                    credit[k] = stamp
                    credited += 1
            k = _in_box(nxt, width, box)
            if credit[k] != stamp:
                credit[k] = stamp
                credited += 1
            j += 1
            if j == i + 1:
                continue
            seen_stamp += 1
            if _leg_fits(
                route[i],
                nxt,
                width,
                elevation,
                land,
                no_fly,
                box,
                credit,
                stamp,
                seen,
                seen_stamp,
                credited,
                height,
                min_clearance,
                tolerance,
                cells,
                t0,
                t1,
            ):
                best = j
                misses = 0
            else:
                misses += 1
        keep[kept] = best
        kept += 1
        i = best
    return keep[:kept]


@njit(cache=True)
def clear_altitudes(waypoints, width, elevation, altitude, min_clearance):
    """Raise ``altitude`` (m AMSL of each waypoint; flat cells ``waypoints``) in place until
    every leg keeps ``min_clearance`` above the terrain everywhere: a leg that dips below lifts
    both its ends by the shortfall (raising a waypoint only lifts its other leg, so one pass
    suffices). Returns the lowest height above the terrain along the legs (m)."""
    n = len(waypoints)
    lowest = np.inf
    if n < 2:
        return altitude[0] - elevation[waypoints[0]]
    size = 1
    for k in range(n - 1):
        r0, c0 = divmod(waypoints[k], width)
        r1, c1 = divmod(waypoints[k + 1], width)
        size = max(size, abs(r1 - r0) + abs(c1 - c0) + 1)
    cells = np.empty(size, np.int64)
    t0 = np.empty(size)
    t1 = np.empty(size)
    for k in range(n - 1):
        r0, c0 = divmod(waypoints[k], width)
        r1, c1 = divmod(waypoints[k + 1], width)
        m = leg_cells(r0, c0, r1, c1, width, cells, t0, t1)
        za = altitude[k]
        zb = altitude[k + 1]
        low = np.inf
        for i in range(m):
            for t in (t0[i], t1[i]):
                low = min(low, za + t * (zb - za) - elevation[cells[i]])
        if low < min_clearance:
            lift = min_clearance - low + _LIFT_MARGIN
            altitude[k] += lift
            altitude[k + 1] += lift
    # Measured once all lifts are made (a lift also raises the neighbouring legs).
    for k in range(n - 1):
        r0, c0 = divmod(waypoints[k], width)
        r1, c1 = divmod(waypoints[k + 1], width)
        m = leg_cells(r0, c0, r1, c1, width, cells, t0, t1)
        for i in range(m):
            for t in (t0[i], t1[i]):
                z = altitude[k] + t * (altitude[k + 1] - altitude[k])
                lowest = min(lowest, z - elevation[cells[i]])
    return lowest
