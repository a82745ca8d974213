"""Benchmarks of the solvers on a finished run: the planner and the campaign's candidate
sorties (``python -m dronego.bench planner`` and ``... campaign``)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from dronego.bench.runs import needed_files, out_folder, run_config
from dronego.fleet.tables import read_fleet_folder


def _search_seconds(table: pd.DataFrame) -> float:
    """Search seconds of a base's plans table, what ``planner.time_limit_s`` bounds: the sum of
    its problems' start (``start_s``) and solver (``solve_s``, with its set-up) seconds, once
    when the fleet is the single route (one route per base: one solve, two rows)."""
    first = table.groupby("problem", sort=False).first()
    search = first["start_s"] + first["solve_s"]
    if "fleet" in first.index and int(first.loc["fleet", "routes"]) == 1:
        return float(search.loc["single"])
    return float(search.sum())


def bench_planner(
    root: Path,
    results: Path,
    config_path: Path | None,
    out: Path | None,
    time_limit_s: float | None,
    iteration_limit: int | None,
    runs: int = 1,
) -> None:
    """Plan every base of the run in ``results`` with :func:`dronego.planner.run.run_planner`
    ``runs`` times (plans written to ``out``, default a temporary folder) and print per base
    and problem the coverage against the best known (:data:`dronego.bench.figures.BEST_KNOWN`),
    the bound and gap, and the base's overhead share (its wall time outside the search, the
    start and the solver that ``planner.time_limit_s`` bounds, over the search's; also without
    the distances, which the workflow computes once per base for the planner and the
    campaign), each as median [min, max] over the runs; with the run's walk when its
    results hold one."""
    import statistics
    import time

    from dronego.bench.figures import (
        against_best,
        best_known,
        format_spread,
        machine_load,
        overhead_share,
    )
    from dronego.planner.plan import PlannerSettings
    from dronego.planner.run import run_planner

    config = run_config(results, config_path, root)
    planner = config["planner"]
    experiment = planner["compare_experiment"]
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
    }
    needed_files(needed, "the planner benchmark")
    walk_files = {
        "summary": results / f"walks/{experiment}/summary.csv",
        "sets": results / f"combine/{experiment}/fleet_routes.csv",
    }
    has_walk = all(path.is_file() for path in walk_files.values())
    bases = pd.read_csv(needed["bases"])
    walk: dict[tuple[int, str], float] = {}
    if has_walk:
        best = pd.read_csv(walk_files["summary"]).set_index("base")["best_coverage_feasible"]
        sets = pd.read_csv(walk_files["sets"])
        for base in bases["base"]:
            walk_set = sets[sets["base"] == base].sort_values("order")
            walk[(int(base), "single")] = float(best.get(base, float("nan")))
            walk[(int(base), "fleet")] = (
                float(walk_set["union_NC"].iloc[-1]) if len(walk_set) else float("nan")
            )
    fleet = read_fleet_folder(root / "config" / "fleet")
    overrides = {}
    if time_limit_s is not None:
        overrides["time_limit_s"] = time_limit_s
    if iteration_limit is not None:
        overrides["iteration_limit"] = iteration_limit
    settings = PlannerSettings.from_config(
        planner, config["walks"]["mfd_km"], fleet, config["seed"], **overrides
    )
    stop = (
        f"{settings.iteration_limit} iterations per problem"
        if settings.iteration_limit
        else f"{settings.time_limit_s:g} s per base, shared by its problems 1 : n"
    )
    print(
        f"planner on {len(bases)} bases of {results} (routes <= {settings.budget_m / 1000:.2f} "
        f"km, solver {stop}), {runs} run(s); {machine_load()}"
    )
    print(
        "best known: issue 22's measurements at the Puerto Rico default run's bases "
        "(dronego.bench.figures.BEST_KNOWN); overhead: (run_planner's wall time - search "
        "time) / search time, the search being the starts and the solver (planner.time_limit_s "
        "bounds both); 'no dist': the same without the distances' time"
        + (f"; walk: experiment {experiment}" if has_walk else "; no walk in these results")
    )
    # figures[(base, problem)][name] = one value per run
    figures: dict[tuple[int, str], dict[str, list[float]]] = {}
    with out_folder(out) as folder:
        for run in range(runs):
            for base in bases["base"]:
                base = int(base)
                start = time.perf_counter()
                table = run_planner(
                    base,
                    needed["field"],
                    needed["bases"],
                    needed["fleet"],
                    settings,
                    Path(folder) / f"{base}.parquet",
                    Path(folder) / f"{base}_progress.csv",
                )
                wall_s = time.perf_counter() - start
                search_s = _search_seconds(table)
                distances_s = float(table["distances_s"].iloc[0])
                for problem, rows in table.groupby("problem", sort=False):
                    row = rows.iloc[0]
                    known = best_known(problem, base)
                    values = {
                        "routes": float(row["routes"]),
                        "clients": float(row["clients"]),
                        "start": float(row["start_coverage"]),
                        "coverage": float(row["set_coverage"]),
                        "best": known,
                        "vs best": against_best(float(row["set_coverage"]), known),
                        "bound": float(row["bound"]),
                        "gap": float(row["gap"]),
                        "best gap": 1 - known / float(row["bound"]),
                        "iterations": float(row["iterations"]),
                        "solve s": float(row["wall_s"]),
                        "prep s": float(row["prepare_s"]),
                        "start s": float(row["start_s"]),
                        "wall s": wall_s,
                        "overhead": overhead_share(wall_s, [search_s]),
                        "no dist": overhead_share(wall_s - distances_s, [search_s]),
                    }
                    if has_walk:
                        values["walk"] = walk[(base, problem)]
                        values["walk ratio"] = (
                            values["coverage"] / values["walk"]
                            if values["walk"] > 0
                            else float("nan")
                        )
                    figure = figures.setdefault((base, problem), {})
                    for name, value in values.items():
                        figure.setdefault(name, []).append(value)
                    print(
                        f"  run {run + 1} base {base} {problem}: coverage {values['coverage']:.1f}"
                        f" (vs best {values['vs best']:.3f}), bound {values['bound']:.1f}, "
                        f"{values['iterations']:.0f} iterations in {values['solve s']:.1f} s, "
                        f"base wall {wall_s:.1f} s, overhead {values['overhead']:.2f} "
                        f"({values['no dist']:.2f} without the distances)",
                        flush=True,
                    )
            print(f"(run {run + 1} of {runs} done; {machine_load()})")
    columns = [
        ("coverage", 1),
        ("vs best", 3),
        ("bound", 1),
        ("gap", 3),
        ("iterations", 0),
        ("solve s", 1),
        ("prep s", 1),
        ("start s", 1),
        ("wall s", 1),
        ("overhead", 2),
        ("no dist", 2),
    ]
    print(
        f"{'base':>4} {'problem':>7} {'n':>2} {'clients':>7} {'best':>7} {'best gap':>8}  "
        + "  ".join(name for name, _ in columns)
        + ("  walk" if has_walk else "")
    )
    for (base, problem), figure in figures.items():
        cells = [f"{name} {format_spread(figure[name], digits)}" for name, digits in columns]
        print(
            f"{base:>4} {problem:>7} {int(figure['routes'][0]):>2} {int(figure['clients'][0]):>7} "
            f"{figure['best'][0]:>7.1f} {figure['best gap'][0]:>8.3f}  "
            + "  ".join(cells)
            + (
                f"  walk {figure['walk'][0]:.1f}  ratio {format_spread(figure['walk ratio'], 2)}"
                if has_walk
                else ""
            )
        )
    print("(each figure: median [min, max] over the runs; vs best: coverage / best known)")
    if has_walk:
        single = [min(f["walk ratio"]) for (_, p), f in figures.items() if p == "single"]
        fleet = [
            statistics.median(f["walk ratio"]) for (_, p), f in figures.items() if p == "fleet"
        ]
        fleet_mean = sum(fleet) / len(fleet) if fleet else float("nan")
        print(
            f"against the walk: single route min ratio {min(single):.2f} (target >= 5 at every "
            f"base: {'met' if min(single) >= 5 else 'NOT met'}); fleet set mean ratio "
            f"{fleet_mean:.2f} (target >= 7: {'met' if fleet_mean >= 7 else 'NOT met'})"
        )


def bench_campaign(
    root: Path,
    results: Path,
    config_path: Path | None,
    out: Path | None,
    time_limit_s: float | None,
    methods: list[str],
) -> None:
    """Plan every base's candidate sorties of the run in ``results`` by each method with
    :func:`dronego.campaign.run.run_sorties` (pools written to ``out``, default a temporary
    folder); fly each pool alone with :func:`dronego.campaign.run.fly_campaign`."""
    import math
    from dataclasses import replace

    from dronego.campaign.inputs import SortieSettings
    from dronego.campaign.run import fly_campaign, run_sorties
    from dronego.campaign.schedule import hours_to
    from dronego.data.field import read_field
    from dronego.export.flight import MissionSettings, flight_track
    from dronego.fleet.reconnaissance import base_drones, base_origin

    config = run_config(results, config_path, root)
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
    }
    needed_files(needed, "the campaign benchmark")
    campaign = dict(config["campaign"])
    if time_limit_s is not None:
        campaign["time_limit_s"] = time_limit_s
    field = read_field(needed["field"])
    bases = pd.read_csv(needed["bases"])
    fleet_table = pd.read_csv(needed["fleet"])
    fleet = read_fleet_folder(root / "config" / "fleet")
    settings = SortieSettings.from_config(
        campaign,
        config["planner"],
        config["walks"]["mfd_km"],
        fleet,
        config["seed"],
        missions=config["missions"],
        bbox=config["region"]["bbox"],
    )
    plan = MissionSettings.from_config(config["missions"])
    schedule, budget_m = settings.schedule, settings.planner.budget_m
    targets = campaign["targets"]
    print(
        f"campaign pools on {len(bases)} bases of {results} (sorties <= {budget_m / 1000:.2f} "
        f"km, {schedule.hours:g} h, turnaround {schedule.turnaround_min:g} min, solver "
        f"{campaign['time_limit_s']:g} s per base"
        + (
            f", {campaign['iteration_limit']} iterations per solve"
            if campaign["iteration_limit"]
            else ""
        )
        + "); each pool's campaign flown by its base's drones alone"
    )
    print(
        f"{'base':>4} {'method':>10} {'drones':>6} {'asked':>5} {'routes':>6} {'wall s':>7} "
        f"{'coverage':>8} {'per s':>6} {'share':>6} "
        + " ".join(f"{f'h to {100 * t:g}%':>9}" for t in targets)
    )
    with out_folder(out) as folder:
        for base in bases["base"]:
            base = int(base)
            drones = base_drones(fleet_table, base, settings.planner.routes)
            asked = drones * schedule.sorties_per_drone(budget_m)
            for method in methods:
                _, pool, facts = run_sorties(
                    base,
                    needed["field"],
                    needed["bases"],
                    needed["fleet"],
                    replace(settings, method=method),
                    Path(folder) / f"{base}_{method}.parquet",
                )
                _, _, curve = fly_campaign(
                    {base: pool},
                    {base: drones},
                    field,
                    {base: base_origin(bases, base)},
                    schedule,
                    budget_m,
                    lambda route: flight_track(field, route, plan).length_m,
                )
                reach = curve[curve["scope"] == "all"]
                hours = [hours_to(curve, "all", t) for t in targets]
                print(
                    f"{base:>4} {method:>10} {drones:>6} {asked:>5} {facts.routes:>6} "
                    f"{facts.wall_s:>7.1f} {facts.set_coverage:>8.1f} "
                    f"{facts.set_coverage / facts.wall_s:>6.1f} "
                    f"{100 * reach['share'].max():>5.1f}% "
                    + " ".join(f"{'-' if math.isnan(h) else f'{h:.2f}':>9}" for h in hours)
                )
