"""The field as the walk kernel sees it: a padded, flattened lattice and its lookup tables.

:class:`FieldArrays` bundles the 2-D arrays of a field and the walk's origin;
:func:`prepare_tables` turns them into :class:`FieldTables`, the padded flat arrays and
tables that :mod:`dronego.walk.kernel` walks on.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

#: Neighbour offsets (row, col): K4 = edges, K8 = + diagonals, K12 = + two cells along the axes.
OFFSETS = np.array(
    [
        (-1, 0),
        (1, 0),
        (0, -1),
        (0, 1),
        (-1, -1),
        (-1, 1),
        (1, -1),
        (1, 1),
        (-2, 0),
        (2, 0),
        (0, -2),
        (0, 2),
    ],
    dtype=np.int64,
)

#: Cells of zero land padded around the grid, so that no neighbour lookup needs a bounds test.
PAD = 2
#: Bits of a walker's per-cell mark: visit count (saturating) and "counted in coverage".
COUNT = np.uint8(127)
SEEN = np.uint8(128)


# The kernel's arguments come in named bundles. numba compiles a namedtuple as a tuple, so a
# bundle costs nothing: its fields reach a jitted callee as separate values, as positional
# arguments would (run_walkers with bundles against the former 38 positional arguments of
# _walk, interleaved on the base 1 benchmark: within 1 % on 1 and 2 threads, uniform and
# learned proposals).


class FieldArrays(NamedTuple):
    """The 2-D arrays of a field and the origin of the walks, as the kernel takes them.

    ``land`` (uint8: 1 on land, 2 on a cell of a no-fly zone, which no move enters or flies
    over, 0 at sea), ``road_class`` (uint8, index of each cell's importance in
    ``class_values``, at most 254 distinct values), ``class_values`` (float64),
    ``elevation`` (float32, m), ``cell`` (cell size, m) and the origin cell
    (``origin_row``, ``origin_col``).
    """

    land: np.ndarray
    road_class: np.ndarray
    class_values: np.ndarray
    elevation: np.ndarray
    cell: float
    origin_row: int
    origin_col: int


class FieldTables(NamedTuple):
    """The padded, flattened field and its lookup tables (from :func:`prepare_tables`).

    ``cell_class`` is 0 on infeasible cells and 1 + the index of the cell's importance in
    ``class_values`` otherwise; ``value_table[class * 128 + visits]`` = importance *
    decay^visits and ``road_table`` its exp; ``home_table[cell]`` = exp(-distance to home in
    cells) on feasible cells within reach, else 0. Per offset k (of :data:`OFFSETS`):
    ``step_offsets[k]`` (flat), ``mid_offsets[k]`` (to the middle cell of a two-cell move),
    ``d_row[k]``, ``d_col[k]`` and ``horizontal[k]`` (m). ``origin`` is the padded flat home
    cell and ``width`` the padded width (the field's width + 2 :data:`PAD`). ``closed`` is 1
    on the padded cells of a no-fly zone (a two-cell move over one is infeasible) and
    ``any_closed`` whether there is one.
    """

    cell_class: np.ndarray
    elevation: np.ndarray
    road_table: np.ndarray
    value_table: np.ndarray
    home_table: np.ndarray
    step_offsets: np.ndarray
    mid_offsets: np.ndarray
    d_row: np.ndarray
    d_col: np.ndarray
    horizontal: np.ndarray
    origin: int
    width: int
    class_values: np.ndarray
    closed: np.ndarray
    any_closed: bool


@njit(cache=True, parallel=True)
def prepare_tables(field, mfd, decay):
    """The padded, flattened ``field`` (:class:`FieldArrays`) and the lookup tables of the
    kernel for walks of at most ``mfd`` m with importance decay ``decay``, as
    :class:`FieldTables`."""
    land = field.land
    road_class = field.road_class
    class_values = field.class_values
    elevation = field.elevation
    cell = field.cell
    origin_row = field.origin_row
    origin_col = field.origin_col
    height, width = land.shape
    wp = width + 2 * PAD
    cells = (height + 2 * PAD) * wp
    class_p = np.zeros(cells, dtype=np.uint8)
    elev_p = np.zeros(cells, dtype=np.float32)
    closed = np.zeros(cells, dtype=np.uint8)
    for r in prange(height):
        for c in range(width):
            qq = (r + PAD) * wp + c + PAD
            if land[r, c] == 1:
                class_p[qq] = road_class[r, c] + 1
            elif land[r, c] == 2:
                closed[qq] = 1
            elev_p[qq] = elevation[r, c]
    # value_table[class * 128 + visits] = importance * decay^visits, road_table = its exp.
    value_table = np.zeros((class_values.shape[0] + 1) * 128)
    road_table = np.zeros((class_values.shape[0] + 1) * 128)
    for i in range(class_values.shape[0]):
        for v in range(128):
            value_table[(i + 1) * 128 + v] = class_values[i] * decay**v
            road_table[(i + 1) * 128 + v] = np.exp(class_values[i] * decay**v)
    # A walker stops once s >= mfd, and its straight distance from home never exceeds s, so
    # every candidate lies within mfd / cell + 2 cells of home.
    radius = int(np.ceil(mfd / cell)) + 3
    side = radius + 1
    ring = np.empty(side * side)  # ring[|dr| * side + |dc|] = exp(-sqrt(dr^2 + dc^2))
    for i in prange(side):
        for j in range(side):
            ring[i * side + j] = np.exp(-np.sqrt(float(i * i + j * j)))
    # home_table[cell] = exp(-distance to home in cells) on feasible cells within reach, else 0.
    home_table = np.zeros(cells)
    for r in prange(max(0, origin_row - radius), min(height, origin_row + radius + 1)):
        for c in range(max(0, origin_col - radius), min(width, origin_col + radius + 1)):
            qq = (r + PAD) * wp + c + PAD
            if class_p[qq] != 0:
                home_table[qq] = ring[abs(r - origin_row) * side + abs(c - origin_col)]
    step_offsets = np.empty(12, dtype=np.int64)
    mid_offsets = np.empty(12, dtype=np.int64)
    d_row = np.empty(12, dtype=np.int64)
    d_col = np.empty(12, dtype=np.int64)
    horizontal = np.empty(12)
    for k in range(12):
        d_row[k] = OFFSETS[k, 0]
        d_col[k] = OFFSETS[k, 1]
        step_offsets[k] = d_row[k] * wp + d_col[k]
        mid_offsets[k] = (d_row[k] // 2) * wp + d_col[k] // 2
        horizontal[k] = cell * np.sqrt(float(d_row[k] * d_row[k] + d_col[k] * d_col[k]))
    origin = (origin_row + PAD) * wp + origin_col + PAD
    return FieldTables(
        cell_class=class_p,
        elevation=elev_p,
        road_table=road_table,
        value_table=value_table,
        home_table=home_table,
        step_offsets=step_offsets,
        mid_offsets=mid_offsets,
        d_row=d_row,
        d_col=d_col,
        horizontal=horizontal,
        origin=origin,
        width=wp,
        class_values=class_values,
        closed=closed,
        any_closed=bool(closed.any()),
    )
