"""Benchmarks of the solvers on a finished run: the planner and the campaign's candidate
sorties (``python -m dronego.bench planner`` and ``... campaign``)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from dronego.bench.runs import needed_files, out_folder, run_config
from dronego.fleet.tables import read_fleet_folder


def bench_planner(
    root: Path,
    results: Path,
    config_path: Path | None,
    out: Path | None,
    time_limit_s: float | None,
    iteration_limit: int | None,
) -> None:
    """Plan every base of the run in ``results`` with :func:`dronego.planner.run.run_planner`
    (plans written to ``out``, default a temporary folder) and compare with the run's walk."""
    from dronego.planner.plan import PlannerSettings
    from dronego.planner.run import run_planner

    config = run_config(results, config_path, root)
    planner = config["planner"]
    experiment = planner["compare_experiment"]
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
        "walk summary": results / f"walks/{experiment}/summary.csv",
        "walk fleet routes": results / f"combine/{experiment}/fleet_routes.csv",
    }
    needed_files(needed, "the planner benchmark compares with a run's walks")
    bases = pd.read_csv(needed["bases"])
    walk_best = pd.read_csv(needed["walk summary"]).set_index("base")["best_coverage_feasible"]
    walk_sets = pd.read_csv(needed["walk fleet routes"])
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
        f"km, solver {stop}) against the walk of experiment {experiment} "
        "(its best feasible single route; its greedy fleet set)"
    )
    header = (
        f"{'base':>4} {'problem':>7} {'n':>2} {'clients':>7} {'prep s':>6} {'start':>7} "
        f"{'coverage':>8} {'claimed':>8} {'bound':>7} {'gap':>5} {'iters':>7} {'solve s':>7} "
        f"{'walk':>7} {'ratio':>6}"
    )
    print(header)
    ratios: dict[str, list[float]] = {"single": [], "fleet": []}
    with out_folder(out) as folder:
        for base in bases["base"]:
            base = int(base)
            table = run_planner(
                base,
                needed["field"],
                needed["bases"],
                needed["fleet"],
                settings,
                Path(folder) / f"{base}.parquet",
                Path(folder) / f"{base}_progress.csv",
            )
            walk_set = walk_sets[walk_sets["base"] == base].sort_values("order")
            walk = {
                "single": float(walk_best.get(base, float("nan"))),
                "fleet": float(walk_set["union_NC"].iloc[-1]) if len(walk_set) else float("nan"),
            }
            for problem in table["problem"].unique():
                row = table[table["problem"] == problem].iloc[0]
                ratio = row["set_coverage"] / walk[problem] if walk[problem] > 0 else float("nan")
                ratios[problem].append(ratio)
                print(
                    f"{base:>4} {problem:>7} {row['routes']:>2} {row['clients']:>7} "
                    f"{row['prepare_s']:>6.1f} {row['start_coverage']:>7.1f} "
                    f"{row['set_coverage']:>8.1f} {row['claimed']:>8.1f} {row['bound']:>7.1f} "
                    f"{row['gap']:>5.2f} {row['iterations']:>7} "
                    f"{row['wall_s']:>7.1f} {walk[problem]:>7.1f} {ratio:>6.2f}"
                )
    single_ok = all(r >= 5 for r in ratios["single"])
    fleet_mean = sum(ratios["fleet"]) / len(ratios["fleet"]) if ratios["fleet"] else float("nan")
    print(
        f"single route: min ratio {min(ratios['single']):.2f} (target >= 5 at every base: "
        f"{'met' if single_ok else 'NOT met'}); fleet set: mean ratio {fleet_mean:.2f} "
        f"(target >= 7: {'met' if fleet_mean >= 7 else 'NOT met'})"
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
