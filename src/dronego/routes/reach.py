"""What a base can reach: the road cells whose over-land round trip fits a route's length.

Every share "of reach" (the combine stage's reach-normalised coverage, the planner's
comparison with the walk, the campaign's curve) divides by the road importance of these
cells: a straight-line disc would also hold cells that no route can reach over land (across
the sea, or farther than the limit along the land).
"""

from __future__ import annotations

import numpy as np

from dronego.data.field import Field
from dronego.routes.graph import land_graph


def reach_cells(field: Field, origin: tuple[int, int], limit_m: float) -> np.ndarray:
    """Flat indices of the road cells (importance > 0) whose over-land round trip from
    ``origin`` (row, col) is at most ``limit_m`` metres (3-D shortest paths on the land graph
    of docs/model.md section 9): those a route of at most ``limit_m`` can film."""
    graph = land_graph(field, origin, limit_m)
    within = (graph.importance > 0) & (2.0 * graph.from_base <= limit_m)
    return np.sort(graph.cells[within]).astype(np.int64)


def reach_importance(field: Field, origin: tuple[int, int], limit_m: float) -> float:
    """Road importance of :func:`reach_cells`: the denominator of every share of reach."""
    return float(field.importance.ravel()[reach_cells(field, origin, limit_m)].sum())
