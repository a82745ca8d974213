"""Plan the reconnaissance routes of one base (docs/model.md section 9): its single-route and
fleet problems, with bounds and the solver's progress."""

import logging

import pandas as pd

from dronego.analysis.combine import reconnaissance_drones
from dronego.data.field import read_field
from dronego.files import atomic_path
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.planner.bound import model_bound, nested_bound
from dronego.planner.plan import PlannerSettings, plan_base, prepare
from dronego.planner.tables import plans_table, progress_table, write_plans
from dronego.walk.batch import base_origin, max_flight_distance_m


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("plan_routes")
    inputs, params = snakemake.input, snakemake.params
    planner = params.planner
    base = int(snakemake.wildcards.base)
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    mfd_m = max_flight_distance_m({"mfd_km": params.mfd_km}, fleet)
    budget_m = mfd_m * (1.0 - float(planner["reserve_share"]))
    fleet_routes = planner["routes"] or max(
        1, round(reconnaissance_drones(pd.read_csv(inputs.fleet), base))
    )
    settings = PlannerSettings(
        budget_m=budget_m,
        time_limit_s=float(planner["time_limit_s"]),
        iteration_limit=planner["iteration_limit"],
        seed=int(params.seed),
        exact_radius_m=float(planner["exact_radius_m"]),
        progress_s=tuple(float(t) for t in planner["progress_s"]),
    )
    field = read_field(inputs.field)
    prepared = prepare(field, base_origin(pd.read_csv(inputs.bases), base), settings)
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
        bounds[problem] = (
            nested_bound(prepared.graph, budget_m, n),
            model_bound(prepared.graph, budget_m, prepared.cell_m, n),
        )
        log.info(
            "%s (%d routes): coverage %.1f (start %.1f, solver claimed %.1f), bound %.1f "
            "(model bound %.1f), %d iterations in %.1f s, lengths %s m",
            problem,
            len(planned.routes),
            planned.set_coverage,
            planned.start_coverage,
            planned.claimed,
            bounds[problem][0],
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
    table, routes = plans_table(base, problems, bounds, facts)
    write_plans(table, routes, snakemake.output.plans)
    with atomic_path(snakemake.output.progress) as tmp:
        progress_table(base, problems).to_csv(tmp, index=False)


main(snakemake)
