"""The planner's entry point (docs/model.md section 9), with explicit paths: a base's
single-route and fleet problems with their bounds and the solver's progress (rule
plan_routes)."""

from __future__ import annotations

import logging

import pandas as pd

from dronego.data.field import read_field
from dronego.files import StrPath, atomic_path
from dronego.fleet.reconnaissance import base_drones, base_origin
from dronego.planner.bound import half_bound, model_bound, nested_bound
from dronego.planner.plan import PlannerSettings, plan_base, prepare
from dronego.planner.tables import plans_table, progress_table, write_plans

log = logging.getLogger(__name__)


def run_planner(
    base: int,
    field_path: StrPath,
    bases_path: StrPath,
    fleet_path: StrPath,
    settings: PlannerSettings,
    plans_path: StrPath,
    progress_path: StrPath,
) -> pd.DataFrame:
    """Plan ``base``'s routes: one route, and one per reconnaissance drone (``settings.routes``,
    the config's ``planner.routes``, or those of results/fleet/fleet.csv). Inputs: the field
    GeoTIFF, results/bases/bases.csv and results/fleet/fleet.csv. Writes the plans
    (Parquet, the walk shards' format) and the solver's progress (CSV); returns the plans'
    table (:func:`~dronego.planner.tables.plans_table`, without routes)."""
    budget_m = settings.budget_m
    fleet_routes = base_drones(pd.read_csv(fleet_path), base, settings.routes)
    field = read_field(field_path)
    prepared = prepare(field, base_origin(pd.read_csv(bases_path), base), settings)
    log.info(
        "base %d: %d road cells within reach of routes up to %.0f m; distances in %.1f s",
        base,
        prepared.clients,
        budget_m,
        prepared.prepare_s,
    )
    problems = plan_base(prepared, fleet_routes, settings)
    bounds = {}
    for problem, planned in problems.items():
        n = 1 if problem == "single" else fleet_routes
        nested = nested_bound(prepared.graph, budget_m, n)
        half = half_bound(prepared.graph, budget_m, n)
        # the planner's bound, upper_bound's value, without computing both twice
        bounds[problem] = (
            min(nested, half),
            model_bound(prepared.graph, budget_m, prepared.cell_m, n),
        )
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
            nested,
            half,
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
    }
    table, planned_routes = plans_table(base, problems, bounds, facts)
    write_plans(table, planned_routes, plans_path)
    with atomic_path(progress_path) as tmp:
        progress_table(base, problems).to_csv(tmp, index=False)
    return table
