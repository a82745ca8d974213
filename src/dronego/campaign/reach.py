"""What a campaign can film: the road cells within reach of each base (docs/model.md
section 10, :func:`dronego.routes.reach.reach_cells`), the scopes of its coverage curve."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from dronego.data.field import Field
from dronego.routes.reach import reach_cells


def campaign_scopes(
    field: Field, origins: Mapping[int, tuple[int, int]], budget_m: float
) -> dict[str, np.ndarray]:
    """The scopes of a campaign's curve, as flat road cells: ``all`` (within reach of any
    base), ``base <b>`` (within reach of base b, sorties of at most ``budget_m`` metres) and
    ``island`` (every road cell on land)."""
    per_base = {f"base {b}": reach_cells(field, origins[b], budget_m) for b in sorted(origins)}
    every = np.unique(np.concatenate(list(per_base.values()))) if per_base else np.zeros(0, int)
    island = np.flatnonzero((field.importance.ravel() > 0) & (field.land.ravel() == 1))
    return {"all": every, **per_base, "island": island}
