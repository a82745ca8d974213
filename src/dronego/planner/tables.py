"""The planner's tables: planned routes in the walk shards' format, solver progress and the
comparison with the walk (docs/outputs.md, results/plans/)."""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np
import pandas as pd

from dronego.data.field import Field
from dronego.planner.bound import gap
from dronego.planner.plan import PlannedSet
from dronego.routes.columns import WALK_COLUMNS
from dronego.routes.reach import reach_importance

#: What a table of planned routes records of how they were planned: the base's road cells
#: within reach and the time to prepare their distances (s), the solver's iterations, wall
#: time (s), time limit (s) and iteration limit (-1: none), and the seed.
SOLVER_COLUMNS = (
    "clients",
    "prepare_s",
    "iterations",
    "wall_s",
    "time_limit_s",
    "iteration_limit",
    "seed",
)

#: Where a base's planning time went (s; docs/outputs.md): reading the inputs (field, tables,
#: distances), computing the distances (rule compute_distances), and per problem its
#: starting solution, its solver (with set-up), flying and measuring its best solution and
#: progress checkpoints, and its bounds. prepare_s (:data:`SOLVER_COLUMNS`) is the land graph
#: and the problem's distances taken from the shared ones.
PHASE_COLUMNS = ("read_s", "distances_s", "start_s", "solve_s", "measure_s", "bound_s")

#: The walk shard columns a planned route fills, then the planner's own.
PLAN_COLUMNS = [
    *WALK_COLUMNS,
    "base",
    "experiment",
    "problem",
    "routes",
    "vehicle",
    "set_coverage",
    "start_coverage",
    "claimed",
    "bound",
    "bound_model",
    "gap",
    *SOLVER_COLUMNS,
    *PHASE_COLUMNS,
]


def plans_table(
    base: int,
    problems: Mapping[str, PlannedSet],
    bounds: Mapping[str, tuple[float, float]],
    facts: Mapping[str, float | int],
    bound_s: Mapping[str, float] | None = None,
) -> tuple[pd.DataFrame, list[np.ndarray]]:
    """One row per planned route of every problem (``single``, ``fleet``) of a base, with the
    walk shards' columns (outcome ``planned``; walker: the route's number within the base)
    and the problem's: its routes, set coverage, start and claimed coverage, ``bounds``
    (tight bound, docs/model.md bound) and gap, and the run ``facts`` (clients, prepare_s,
    iteration_limit (-1: none), seed, read_s, distances_s); the solver's iterations, wall and
    time limit (s) and the times of the phases (:data:`PHASE_COLUMNS`: start_s, solve_s,
    measure_s, and ``bound_s``, s per problem; NaN where not given) are each problem's.
    Returns the table and the routes (flat cell indices) in its row order."""
    rows, routes = [], []
    for problem, planned in problems.items():
        bound, bound_model = bounds[problem]
        for vehicle, (cells, length, coverage) in enumerate(
            zip(planned.routes, planned.distance_m, planned.coverage, strict=True), start=1
        ):
            rows.append(
                {
                    "walker": len(rows),
                    "alpha": np.nan,
                    "beta": np.nan,
                    "outcome": "planned",
                    "moves": len(cells) - 1,
                    "proposals": 0,
                    "distance_m": float(length),
                    "coverage": float(coverage),
                    "base": int(base),
                    "experiment": "planner",
                    "problem": problem,
                    "routes": len(planned.routes),
                    "vehicle": vehicle,
                    "set_coverage": planned.set_coverage,
                    "start_coverage": planned.start_coverage,
                    "claimed": planned.claimed,
                    "bound": float(bound),
                    "bound_model": float(bound_model),
                    "gap": gap(planned.set_coverage, bound),
                    "iterations": planned.iterations,
                    "wall_s": planned.wall_s,
                    "time_limit_s": planned.time_limit_s,
                    "start_s": planned.start_s,
                    "solve_s": planned.solve_s,
                    "measure_s": planned.measure_s,
                    "bound_s": np.nan if bound_s is None else float(bound_s[problem]),
                    **facts,
                }
            )
            routes.append(np.asarray(cells, dtype=np.int64))
    return pd.DataFrame(rows, columns=PLAN_COLUMNS), routes


def progress_table(base: int, problems: Mapping[str, PlannedSet]) -> pd.DataFrame:
    """Set coverage and claimed coverage of each problem's best solution at the solver times
    of ``progress_s`` (columns base, problem, routes, time_s, set_coverage, claimed)."""
    rows = [
        {
            "base": int(base),
            "problem": problem,
            "routes": len(planned.routes),
            "time_s": t,
            "set_coverage": coverage,
            "claimed": claimed,
        }
        for problem, planned in problems.items()
        for t, coverage, claimed in planned.progress
    ]
    return pd.DataFrame(
        rows, columns=["base", "problem", "routes", "time_s", "set_coverage", "claimed"]
    )


def write_plans(
    table: pd.DataFrame, routes: list[np.ndarray], path: str | os.PathLike[str]
) -> None:
    """Write the plans as Parquet with the walk shards' ``route`` column (list of flat cell
    indices, int32), atomically."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from dronego.files import atomic_path

    arrow = pa.Table.from_pandas(table, preserve_index=False)
    offsets = np.concatenate([[0], np.cumsum([len(r) for r in routes])]).astype(np.int32)
    cells = np.concatenate(routes).astype(np.int32) if routes else np.zeros(0, np.int32)
    arrow = arrow.append_column(
        "route", pa.ListArray.from_arrays(pa.array(offsets), pa.array(cells))
    )
    with atomic_path(path) as tmp:
        pq.write_table(arrow, tmp, compression="zstd")


def _union(field_importance: np.ndarray, routes) -> float:
    cells = np.unique(np.concatenate([np.asarray(r, dtype=np.int64) for r in routes]))
    return float(field_importance[cells].sum())


def compare_with_walk(
    plans: pd.DataFrame,
    field: Field,
    bases: pd.DataFrame,
    walk_summary: pd.DataFrame,
    walk_fleet_routes: pd.DataFrame,
    mfd_m: float,
    experiment: str,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The planner against the walk, per base and problem, and the fleet routes table.

    ``plans``: the plans of every base with routes; ``walk_summary`` and
    ``walk_fleet_routes``: results/walks/{experiment}/summary.csv and
    results/combine/{experiment}/fleet_routes.csv. The single route is compared with the
    walk's best feasible route, the fleet set with the walk's greedy fleet set (section 8),
    both from the same base with the same MFD; coverage is also divided by the road
    importance within reach of the base, over land with round trips of at most the MFD
    (reach-normalised, :func:`dronego.routes.reach.reach_importance`, as in the combine
    stage).
    Returns (summary, fleet_routes) in the formats of docs/outputs.md."""
    importance = field.importance.ravel().astype(float)
    origin = bases.set_index("base")
    summary_rows, fleet_rows = [], []
    walk_best = walk_summary.set_index("base")["best_coverage_feasible"]
    for (base, problem), group in plans.groupby(["base", "problem"], sort=True):
        group = group.sort_values("vehicle")
        base = int(base)
        reach = reach_importance(
            field, (int(origin.loc[base, "row"]), int(origin.loc[base, "col"])), mfd_m
        )
        coverage = _union(importance, group["route"])
        walk_set = walk_fleet_routes[walk_fleet_routes["base"] == base].sort_values("order")
        if problem == "single":
            walk_cov = float(walk_best.get(base, np.nan))
            walk_routes = 1
        else:
            walk_cov = float(walk_set["union_NC"].iloc[-1]) if len(walk_set) else np.nan
            walk_routes = len(walk_set)
        first = group.iloc[0]
        summary_rows.append(
            {
                "base": base,
                "problem": problem,
                "routes": len(group),
                "coverage": coverage,
                "reach_importance": reach,
                "reach_normalised": coverage / reach if reach > 0 else np.nan,
                "bound": float(first["bound"]),
                "bound_model": float(first["bound_model"]),
                "gap": gap(coverage, float(first["bound"])),
                "start_coverage": float(first["start_coverage"]),
                "claimed": float(first["claimed"]),
                "walk_experiment": experiment,
                "walk_routes": walk_routes,
                "walk_coverage": walk_cov,
                "walk_reach_normalised": walk_cov / reach if reach > 0 else np.nan,
                "ratio": coverage / walk_cov if walk_cov > 0 else np.nan,
                "wall_s": float(first["wall_s"]),
                "iterations": int(first["iterations"]),
                "time_limit_s": float(first["time_limit_s"]),
                "iteration_limit": int(first["iteration_limit"]),
                "prepare_s": float(first["prepare_s"]),
                "clients": int(first["clients"]),
            }
        )
        if problem == "fleet":
            for order, r in enumerate(group.itertuples(), start=1):
                union = _union(importance, group["route"].iloc[:order])
                fleet_rows.append(
                    {
                        "experiment": "planner",
                        "base": base,
                        "order": order,
                        "walker": int(r.walker),
                        "coverage": float(r.coverage),
                        "union_NC": union,
                        "reach_normalised": union / reach if reach > 0 else np.nan,
                    }
                )
    fleet_routes = pd.DataFrame(
        fleet_rows,
        columns=[
            "experiment",
            "base",
            "order",
            "walker",
            "coverage",
            "union_NC",
            "reach_normalised",
        ],
    )
    return pd.DataFrame(summary_rows), fleet_routes
