"""The planner's entry points (docs/model.md section 9), with explicit paths: a base's client
distances (:func:`run_distances`, rule compute_distances) and its single-route and fleet
problems with their bounds and the solver's progress (:func:`run_planner`, rule
plan_routes)."""

from __future__ import annotations

import logging
import time

import pandas as pd

from dronego.data.field import read_field
from dronego.files import StrPath, atomic_path
from dronego.fleet.reconnaissance import base_drones, base_origin
from dronego.planner.bound import half_bound, model_bound, nested_bound
from dronego.planner.distances import base_distances, read_distances, write_distances
from dronego.planner.plan import PlannerSettings, plan_base, prepare
from dronego.planner.tables import plans_table, progress_table, write_plans

log = logging.getLogger(__name__)


def run_distances(
    base: int,
    field_path: StrPath,
    bases_path: StrPath,
    budget_m: float,
    exact_radius_m: float,
    distances_path: StrPath,
) -> None:
    """Compute ``base``'s client distances for routes of at most ``budget_m`` metres (the
    route budget, the largest of the planner's and the campaign's) with ``exact_radius_m``
    (``planner.exact_radius_m``) and write them to ``distances_path``
    (:mod:`dronego.planner.distances`). Inputs: the field GeoTIFF and
    results/bases/bases.csv."""
    field = read_field(field_path)
    origin = base_origin(pd.read_csv(bases_path), base)
    distances, graph = base_distances(field, base, origin, budget_m, exact_radius_m)
    began = time.perf_counter()
    write_distances(distances, distances_path)
    log.info(
        "base %d: distances of %d road cells within reach of routes up to %.0f m (land graph "
        "of %d cells) in %.1f s, written in %.1f s",
        base,
        len(distances.cells) - 1,
        budget_m,
        len(graph.cells),
        distances.compute_s,
        time.perf_counter() - began,
    )


def run_planner(
    base: int,
    field_path: StrPath,
    bases_path: StrPath,
    fleet_path: StrPath,
    settings: PlannerSettings,
    plans_path: StrPath,
    progress_path: StrPath,
    distances_path: StrPath | None = None,
) -> pd.DataFrame:
    """Plan ``base``'s routes: one route, and one per reconnaissance drone (``settings.routes``,
    the config's ``planner.routes``, or those of results/fleet/fleet.csv). Inputs: the field
    GeoTIFF, results/bases/bases.csv, results/fleet/fleet.csv and the base's distances
    (results/plans/distances/{base}.npz, :func:`run_distances`; None: computed here). Writes
    the plans (Parquet, the walk shards' format) and the solver's progress (CSV); returns the
    plans' table (:func:`~dronego.planner.tables.plans_table`, without routes)."""
    began = time.perf_counter()
    budget_m = settings.budget_m
    fleet_routes = base_drones(pd.read_csv(fleet_path), base, settings.routes)
    field = read_field(field_path)
    origin = base_origin(pd.read_csv(bases_path), base)
    distances = None
    if distances_path is not None:
        distances = read_distances(distances_path)
        distances.check(base, origin, budget_m, settings.exact_radius_m)
    read_s = time.perf_counter() - began
    prepared = prepare(field, origin, settings, distances)
    log.info(
        "base %d: %d road cells within reach of routes up to %.0f m; inputs read in %.1f s, "
        "land graph and distances (%s) in %.1f s",
        base,
        prepared.clients,
        budget_m,
        read_s,
        "computed" if distances is None else f"read, computed in {distances.compute_s:.1f} s",
        prepared.prepare_s,
    )
    # the bounds come first, so the log tells what the solver's progress is measured against
    bounds, bound_s, parts = {}, {}, {}
    for problem, n in (("single", 1), ("fleet", fleet_routes)):
        started = time.perf_counter()
        parts[problem] = (
            nested_bound(prepared.graph, budget_m, n),
            half_bound(prepared.graph, budget_m, n),
        )
        # the planner's bound, upper_bound's value, without computing both twice
        bounds[problem] = (
            min(parts[problem]),
            model_bound(prepared.graph, budget_m, prepared.cell_m, n),
        )
        bound_s[problem] = time.perf_counter() - started
        log.info(
            "%s (%d routes): bound %.1f (nested %.1f, half-step %.1f, model bound %.1f) in %.1f s",
            problem,
            n,
            bounds[problem][0],
            *parts[problem],
            bounds[problem][1],
            bound_s[problem],
        )
    problems = plan_base(prepared, fleet_routes, settings)
    for problem, planned in problems.items():
        log.info(
            "%s (%d routes): coverage %.1f (start %.1f, solver claimed %.1f), bound %.1f "
            "(nested %.1f, half-step %.1f, model bound %.1f), %d iterations in %.1f s, "
            "lengths %s m",
            problem,
            len(planned.routes),
            planned.set_coverage,
            planned.start_coverage,
            planned.claimed,
            bounds[problem][0],
            *parts[problem],
            bounds[problem][1],
            planned.iterations,
            planned.wall_s,
            ", ".join(f"{d:.0f}" for d in planned.distance_m),
        )
    facts = {
        "clients": prepared.clients,
        "prepare_s": prepared.prepare_s,
        "iteration_limit": -1 if settings.iteration_limit is None else settings.iteration_limit,
        "seed": settings.seed,
        "read_s": read_s,
        "distances_s": prepared.prepare_s if distances is None else distances.compute_s,
    }
    table, planned_routes = plans_table(base, problems, bounds, facts, bound_s)
    started = time.perf_counter()
    write_plans(table, planned_routes, plans_path)
    with atomic_path(progress_path) as tmp:
        progress_table(base, problems).to_csv(tmp, index=False)
    log.info(
        "base %d: plans written in %.1f s; %.1f s in all, %.1f s of it in the solver",
        base,
        time.perf_counter() - started,
        time.perf_counter() - began,
        sum(p.wall_s for p in {id(p): p for p in problems.values()}.values()),
    )
    return table
