"""Independent placement validator, used on every packing the system outputs.

Deliberately shares no code with ``dronego.packing`` or ``dronego.container``.
"""

from __future__ import annotations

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
