"""Exact 3-D orthogonal packing of a few boxes into one bin (a drone's cargo bay).

Boxes may take any of the 6 axis-aligned rotations and must not overlap. The
decision is exact: a placement when one exists, otherwise a proof, either a
bound (a box fits in no rotation; total volume exceeds the bin) or an
exhausted search. The search places boxes at *normal pattern* coordinates
(sums of box edges, Christofides & Whitlock 1977; Herz 1972): every feasible
packing can be pushed towards the origin until each box touches a wall or
another box on every axis, and then all its coordinates are such sums, so
searching them is complete. Units are whatever the inputs use (inches here).

A search that would visit more than ``node_limit`` placements stops undecided: its
outcome is ``"search limit"``, reported as not feasible (no placement to fly), never an
exception.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

Dims = tuple[int, int, int]


@dataclass(frozen=True)
class Placement:
    """A box ``name`` with its corner at (x, y, z) and edges (dx, dy, dz) along the bin axes."""

    name: str
    x: int
    y: int
    z: int
    dx: int
    dy: int
    dz: int

    def as_dict(self) -> dict[str, int | str]:
        """Plain-dict form for JSON output."""
        return {
            "name": self.name,
            "x": self.x,
            "y": self.y,
            "z": self.z,
            "dx": self.dx,
            "dy": self.dy,
            "dz": self.dz,
        }


#: Outcomes of a packing decision: a placement found, proved not to fit, or undecided.
PLACED, DOES_NOT_FIT, SEARCH_LIMIT = "placed", "does not fit", "search limit"


@dataclass
class PackResult:
    """Outcome of :func:`pack_bin`: ``feasible`` with ``placements``, or a ``reason``.

    ``outcome`` is :data:`PLACED`, :data:`DOES_NOT_FIT` (proved) or :data:`SEARCH_LIMIT`
    (undecided: the search stopped at its node limit; ``feasible`` is False).
    """

    feasible: bool
    placements: list[Placement] = field(default_factory=list)
    reason: str = ""
    nodes: int = 0
    outcome: str = ""

    def __post_init__(self) -> None:
        if not self.outcome:
            self.outcome = PLACED if self.feasible else DOES_NOT_FIT

    @property
    def decided(self) -> bool:
        """Whether the search decided the instance (False at the node limit)."""
        return self.outcome != SEARCH_LIMIT


class _SearchLimit(Exception):
    """Raised inside the search when it reaches its node limit."""


#: Default node limit of :func:`pack_bin` (cargo-bay instances need a few thousand).
NODE_LIMIT = 5_000_000


def rotations(dims: Sequence[int]) -> list[Dims]:
    """The distinct axis-aligned rotations (edge permutations) of a box, at most 6."""
    return sorted(set(itertools.permutations(int(d) for d in dims)))  # type: ignore[arg-type]


def normal_patterns(edges: Sequence[Sequence[int]], limit: int) -> list[int]:
    """All sums of at most one edge per box, each box contributing any one of ``edges[i]``
    (or nothing), up to ``limit``: the coordinates a normal-pattern packing can use."""
    sums = {0}
    for options in edges:
        sums |= {s + e for s in sums for e in set(options) if s + e <= limit}
    return sorted(sums)


def overlaps(a: tuple[int, ...], b: tuple[int, ...]) -> bool:
    """Whether boxes a and b, each (x, y, z, dx, dy, dz), share interior volume."""
    return (
        a[0] < b[0] + b[3]
        and b[0] < a[0] + a[3]
        and a[1] < b[1] + b[4]
        and b[1] < a[1] + a[4]
        and a[2] < b[2] + b[5]
        and b[2] < a[2] + a[5]
    )


def pack_bin(
    bin_dims: Sequence[int],
    boxes: Sequence[tuple[str, Sequence[int]]],
    node_limit: int = NODE_LIMIT,
) -> PackResult:
    """Decide whether ``boxes`` (name, edges) fit orthogonally into ``bin_dims`` (integers).

    Returns a :class:`PackResult` with a placement for every box when feasible, or the
    reason when not. A search that would take more than ``node_limit`` nodes stops
    undecided: outcome ``"search limit"``, ``feasible`` False, reason
    ``"search limit: N nodes (undecided)"``.
    """
    size = tuple(int(v) for v in bin_dims)
    if not boxes:
        return PackResult(True, [], "nothing to pack")
    options = []
    for name, dims in boxes:
        fitting = [r for r in rotations(dims) if all(r[a] <= size[a] for a in range(3))]
        if not fitting:
            return PackResult(
                False, [], f"bound: {name} {tuple(dims)} fits in no rotation of the bin {size}"
            )
        options.append((name, tuple(sorted(int(d) for d in dims)), fitting))
    volume = sum(d[0] * d[1] * d[2] for _, d, _ in options)
    capacity = size[0] * size[1] * size[2]
    if volume > capacity:
        return PackResult(False, [], f"bound: box volume {volume} exceeds bin volume {capacity}")

    # Largest boxes first; identical boxes next to each other for symmetry breaking.
    order = sorted(
        range(len(options)), key=lambda i: (-_volume(options[i][1]), options[i][1], options[i][0])
    )
    items = [options[i] for i in order]
    patterns = [normal_patterns([[r[a] for r in it[2]] for it in items], size[a]) for a in range(3)]
    placed: list[tuple[int, ...]] = []
    nodes = 0

    def search(k: int) -> bool:
        nonlocal nodes
        if k == len(items):
            return True
        _, key, fitting = items[k]
        same_as_previous = k > 0 and items[k - 1][1] == key
        previous = placed[-1] if same_as_previous else None
        for r in fitting:
            for x in patterns[0]:
                if x + r[0] > size[0]:
                    break
                for y in patterns[1]:
                    if y + r[1] > size[1]:
                        break
                    for z in patterns[2]:
                        if z + r[2] > size[2]:
                            break
                        candidate = (x, y, z, *r)
                        if previous is not None and candidate <= previous:
                            continue  # identical boxes: keep one order of their placements
                        nodes += 1
                        if nodes > node_limit:
                            raise _SearchLimit
                        if any(overlaps(candidate, other) for other in placed):
                            continue
                        placed.append(candidate)
                        if search(k + 1):
                            return True
                        placed.pop()
        return False

    try:
        found = search(0)
    except _SearchLimit:
        reason = f"search limit: {node_limit} nodes (undecided)"
        return PackResult(False, [], reason, node_limit, SEARCH_LIMIT)
    if found:
        result = [Placement(it[0], *p) for it, p in zip(items, placed, strict=True)]
        return PackResult(True, result, "placement found", nodes)
    return PackResult(False, [], f"exhausted search over normal patterns ({nodes} nodes)", nodes)


def _volume(dims: Sequence[int]) -> int:
    return int(dims[0]) * int(dims[1]) * int(dims[2])
