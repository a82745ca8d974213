"""What a campaign can film: the road cells within reach of each base (docs/model.md
section 10), the scopes of its coverage curve."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dronego.data.field import Field
from dronego.planner.graph import land_graph


def reach_cells(field: Field, origin: tuple[int, int], budget_m: float) -> np.ndarray:
    """Flat indices of the road cells (importance > 0) whose over-land round trip from
    ``origin`` (row, col) is at most ``budget_m`` metres: those a sortie can film."""
    graph = land_graph(field, origin, budget_m)
    within = (graph.importance > 0) & (2.0 * graph.from_base <= budget_m)
    return np.sort(graph.cells[within]).astype(np.int64)


def campaign_scopes(
    field: Field, origins: Mapping[int, tuple[int, int]], budget_m: float
) -> dict[str, np.ndarray]:
    """The scopes of a campaign's curve, as flat road cells: ``all`` (within reach of any
    base), ``base <b>`` (within reach of base b) and ``island`` (every road cell on land)."""
    per_base = {f"base {b}": reach_cells(field, origins[b], budget_m) for b in sorted(origins)}
    every = np.unique(np.concatenate(list(per_base.values()))) if per_base else np.zeros(0, int)
    island = np.flatnonzero((field.importance.ravel() > 0) & (field.land.ravel() == 1))
    return {"all": every, **per_base, "island": island}
