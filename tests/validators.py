"""Independent placement validator, used on every packing the system outputs.

Deliberately shares no code with ``dronego.fleet.packing`` or ``dronego.fleet.container``.
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterable, Sequence

import numpy as np


def check_placements(
    bin_size: Sequence[int],
    placements: Iterable[tuple[str, int, int, int, int, int, int]],
    expected: Iterable[tuple[str, Sequence[int]]] | None = None,
) -> None:
    """Assert that boxes (name, x, y, z, dx, dy, dz) lie inside the bin, do not overlap, and
    (when ``expected`` (name, edges) is given) are exactly the expected boxes, each in an
    allowed rotation (its edges a permutation of the box's)."""
    size = tuple(int(v) for v in bin_size)
    occupied = np.zeros(size, dtype=np.uint8)
    seen = []
    for name, x, y, z, dx, dy, dz in placements:
        assert min(dx, dy, dz) > 0, f"{name}: empty box"
        assert x >= 0 and y >= 0 and z >= 0, f"{name} at ({x}, {y}, {z}) is outside the bin"
        assert x + dx <= size[0] and y + dy <= size[1] and z + dz <= size[2], (
            f"{name} at ({x}, {y}, {z}) size ({dx}, {dy}, {dz}) sticks out of the bin {size}"
        )
        cell = occupied[x : x + dx, y : y + dy, z : z + dz]
        assert not cell.any(), f"{name} at ({x}, {y}, {z}) overlaps another box"
        cell[...] = 1
        seen.append((name, tuple(sorted((dx, dy, dz)))))
    if expected is not None:
        want = Counter((name, tuple(sorted(int(v) for v in dims))) for name, dims in expected)
        assert Counter(seen) == want, f"placed {Counter(seen)} but expected {want}"


def route_length_m(cells: Sequence[int], elevation: np.ndarray, cell_m: float) -> float:
    """3-D length (m) of a route of flat cell indices (row * width + col) flown at constant
    height above ground: each step is sqrt(horizontal^2 + dz^2); a two-cell step along an axis
    goes over its middle cell, as two such segments. Written from docs/model.md section 6 alone."""
    rows, cols = np.divmod(np.asarray(cells, dtype=np.int64), elevation.shape[1])
    total = 0.0
    for r0, c0, r1, c1 in zip(rows[:-1], cols[:-1], rows[1:], cols[1:], strict=True):
        dr, dc = int(r1 - r0), int(c1 - c0)
        if max(abs(dr), abs(dc)) == 2:  # K12: two cells along an axis, over the middle one
            rm, cm = r0 + dr // 2, c0 + dc // 2
            points = [(r0, c0), (rm, cm), (r1, c1)]
        else:
            points = [(r0, c0), (r1, c1)]
        for (ra, ca), (rb, cb) in itertools.pairwise(points):
            horizontal = cell_m * float(np.hypot(rb - ra, cb - ca))
            dz = float(elevation[rb, cb]) - float(elevation[ra, ca])
            total += float(np.sqrt(horizontal**2 + dz**2))
    return total


def check_route(
    cells: Sequence[int],
    origin: int,
    land: np.ndarray,
    elevation: np.ndarray,
    cell_m: float,
    mfd_m: float,
    K: int,
    distance_m: float | None = None,
) -> float:
    """Assert that a route (flat cell indices) is a feasible reconnaissance route: it starts
    and ends at ``origin`` with at least one move, every step is a move of the K rule (K8:
    the 8 neighbours; K12: also two cells along an axis; K4: edge neighbours only), every cell
    it moves into is on land, and its 3-D length is at most ``mfd_m`` (and equals
    ``distance_m`` when given). Returns the length (m)."""
    cells = np.asarray(cells, dtype=np.int64)
    assert len(cells) >= 2, "a route needs at least one move"
    assert cells[0] == origin and cells[-1] == origin, "a route goes from its base to its base"
    rows, cols = np.divmod(cells, land.shape[1])
    dr, dc = np.diff(rows), np.diff(cols)
    chebyshev = np.maximum(np.abs(dr), np.abs(dc))
    edge = np.abs(dr) + np.abs(dc) == 1
    two_along_axis = ((np.abs(dr) == 2) & (dc == 0)) | ((dr == 0) & (np.abs(dc) == 2))
    allowed = {4: edge, 8: chebyshev == 1, 12: (chebyshev == 1) | two_along_axis}[K]
    assert allowed.all(), f"step {int(np.argmin(allowed))} is not a K{K} move"
    assert (land[rows[1:], cols[1:]] == 1).all(), "the route moves into a sea cell"
    length = route_length_m(cells, elevation, cell_m)
    assert length <= mfd_m + 1e-6, f"route of {length:.1f} m is longer than MFD {mfd_m:.1f} m"
    if distance_m is not None:
        assert abs(length - distance_m) <= 1e-6 * max(1.0, length), (
            f"route length {length:.3f} m but the table says {distance_m:.3f} m"
        )
    return length
