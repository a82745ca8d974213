"""Candidate sorties of a base for the campaign (docs/model.md section 10): the planner's, or
the walk's feasible routes.

The planner's pool holds as many sorties as the base's drones can fly within the horizon,
planned in one of two ways (``method``):

- ``joint``: one prize-collecting solve whose vehicles are all those sorties
  (:func:`dronego.planner.plan.plan_routes` with that many routes), so the solver shares the
  road network out between them;
- ``sequential``: one single-route solve per sortie, each on the importance the sorties before
  it left (the residual), started from road-following loops on the residual; the solver time
  is shared equally between the solves.

The scheduler (:mod:`dronego.campaign.schedule`) then flies the pool in time order, each
drone taking the candidate that adds the most.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from dronego.campaign.schedule import Pool, filmed_cells
from dronego.errors import ConfigError
from dronego.planner.plan import PlannerSettings, Prepared, plan_routes
from dronego.planner.tables import SOLVER_COLUMNS
from dronego.routes.columns import WALK_COLUMNS

#: A pool's table (results/campaign/planner/pool/{base}.parquet): the walk shards' columns
#: (walker: the route's id), then the pool's facts.
POOL_COLUMNS = [
    *WALK_COLUMNS,
    "base",
    "experiment",
    "method",
    "sorties",
    "set_coverage",
    "start_coverage",
    *SOLVER_COLUMNS,
]

#: The ways to plan the planner's pool (config ``campaign.method``).
METHODS = ("joint", "sequential")


@dataclass
class PoolFacts:
    """How a planner pool was made: ``method``, ``sorties`` asked for, routes planned, the
    importance of their union ``set_coverage`` (and of the joint solve's starting solution,
    ``start_coverage``; NaN for sequential), solver ``iterations`` and ``wall_s`` (s,
    loops, solves and flying)."""

    method: str
    sorties: int
    routes: int
    set_coverage: float
    start_coverage: float
    iterations: int
    wall_s: float


def _residual(prepared: Prepared, filmed: np.ndarray) -> Prepared:
    """``prepared`` with the importance and prize of the ``filmed`` cells (bool, flat field
    cells) set to 0, its solver neighbourhood to be computed anew from the new prizes."""
    graph = prepared.graph
    gone = filmed[graph.cells]
    importance = np.where(gone, 0.0, graph.importance)
    prize = np.where(gone[prepared.nodes], 0, prepared.prize)
    return replace(
        prepared, graph=replace(graph, importance=importance), prize=prize, neighbours=None
    )


def planner_pool(
    prepared: Prepared,
    sorties: int,
    settings: PlannerSettings,
    field_size: int,
    method: str = "joint",
    given: Sequence[Sequence[int]] = (),
) -> tuple[Pool, PoolFacts]:
    """``sorties`` candidate sorties from the base of ``prepared`` (module docstring), best
    first by their own coverage (joint) or in planning order (sequential). ``settings``:
    ``time_limit_s`` is the solver time of the whole pool; an iteration limit applies to each
    solve. ``field_size``: the number of cells of the field (routes are flat field cells).
    ``given``: routes (flat field cells, e.g. another pool's) that start the joint solve's
    first routes (:func:`given_visits`), their starts not built again (the sequential method
    plans without them)."""
    if method not in METHODS:
        raise ConfigError(f"config key campaign.method: {method!r} is not one of {METHODS}")
    if sorties < 1:
        raise ConfigError(
            f"config key campaign.hours: no sortie fits in the horizon ({sorties} sorties to "
            "plan at a base, not >= 1); a sortie of the full budget must land within it, "
            "inside one of its flying windows (campaign.windows)"
        )
    start = time.perf_counter()
    if method == "joint":
        planned = plan_routes(prepared, sorties, settings, given_visits(prepared, given))
        routes, lengths = planned.routes, planned.distance_m
        facts = (planned.set_coverage, planned.start_coverage, planned.iterations)
    else:
        filmed = np.zeros(field_size, dtype=bool)
        share = replace(settings, time_limit_s=settings.time_limit_s / sorties)
        routes, lengths, iterations = [], [], 0
        importance = np.zeros(field_size)
        importance[prepared.graph.cells] = prepared.graph.importance
        for _ in range(sorties):
            residual = _residual(prepared, filmed)
            if residual.prize.sum() <= 0:
                break
            planned = plan_routes(residual, 1, share)
            if not planned.routes or planned.set_coverage <= 0:
                break
            iterations += planned.iterations
            routes.append(planned.routes[0])
            lengths.append(planned.distance_m[0])
            filmed[filmed_cells(planned.routes[0], prepared.graph.field_width)] = True
        union = float(importance[filmed].sum())
        facts = (union, float("nan"), iterations)
    pool = Pool(
        routes=list(routes), length_m=np.asarray(lengths), ids=np.arange(1, len(routes) + 1)
    )
    return pool, PoolFacts(
        method=method,
        sorties=sorties,
        routes=len(routes),
        set_coverage=float(facts[0]),
        start_coverage=float(facts[1]),
        iterations=int(facts[2]),
        wall_s=time.perf_counter() - start,
    )


def given_visits(prepared: Prepared, routes: Sequence[Sequence[int]]) -> list[list[int]]:
    """The client visits (location indices of ``prepared``) of each of ``routes`` (flat field
    cells): every client cell it flies over, in its order, once."""
    graph = prepared.graph
    location = {int(graph.cells[n]): i for i, n in enumerate(prepared.nodes) if i > 0}
    out = []
    for route in routes:
        seen: dict[int, None] = {}
        for cell in np.asarray(route, dtype=np.int64):
            if int(cell) in location:
                seen.setdefault(location[int(cell)], None)
        out.append(list(seen))
    return out


def walk_pool(walks: pd.DataFrame, budget_m: float) -> Pool:
    """The feasible walk routes (outcome ``home``) of one base no longer than ``budget_m``
    (m), best first (coverage, then walker); ids are the walkers."""
    feasible = walks[(walks["outcome"] == "home") & (walks["distance_m"] <= budget_m)]
    feasible = feasible.sort_values(["coverage", "walker"], ascending=[False, True])
    return Pool(
        routes=[np.asarray(r, dtype=np.int64) for r in feasible["route"]],
        length_m=feasible["distance_m"].to_numpy(dtype=float),
        ids=feasible["walker"].to_numpy(dtype=np.int64),
    )


def pool_table(
    base: int, pool: Pool, facts: PoolFacts, prepared: Prepared, settings: PlannerSettings
) -> pd.DataFrame:
    """One row per candidate sortie of a planner pool (:data:`POOL_COLUMNS`: the walk shards'
    columns with outcome ``planned``, then how the pool was made), in the pool's order."""
    importance = np.zeros(int(prepared.graph.cells.max()) + 1)
    importance[prepared.graph.cells] = prepared.graph.importance
    rows = [
        {
            "walker": int(i),
            "alpha": np.nan,
            "beta": np.nan,
            "outcome": "planned",
            "moves": len(route) - 1,
            "proposals": 0,
            "distance_m": float(length),
            "coverage": float(importance[np.unique(route)].sum()),
            "base": int(base),
            "experiment": "campaign",
            "method": facts.method,
            "sorties": facts.sorties,
            "set_coverage": facts.set_coverage,
            "start_coverage": facts.start_coverage,
            "clients": prepared.clients,
            "prepare_s": prepared.prepare_s,
            "iterations": facts.iterations,
            "wall_s": facts.wall_s,
            "time_limit_s": settings.time_limit_s,
            "iteration_limit": -1 if settings.iteration_limit is None else settings.iteration_limit,
            "seed": settings.seed,
        }
        for i, route, length in zip(pool.ids, pool.routes, pool.length_m, strict=True)
    ]
    return pd.DataFrame(rows, columns=POOL_COLUMNS)


def read_pool(table: pd.DataFrame) -> Pool:
    """A pool back from its table (with the ``route`` column), in the table's order."""
    return Pool(
        routes=[np.asarray(r, dtype=np.int64) for r in table["route"]],
        length_m=table["distance_m"].to_numpy(dtype=float),
        ids=table["walker"].to_numpy(dtype=np.int64),
    )
