"""Benchmarks that print figures: ``python -m dronego.bench packing``, ``... walks``,
``... planner`` and ``... campaign``.

``walks``: the walk engine on the Puerto Rico field from base 1 (K = 8, modified model):
walks and accepted moves per second on 1 thread and on all cores, compile time apart, and
the plain-Python reference (:mod:`dronego.walk.reference`) on a small sample, with their ratio.
Targets: 10 000 walks in at most 1 s on 2 cores, at least 10 million accepted moves per
second per core, at least 500 times the reference per core.

``planner``: the planner (docs/model.md section 9) on every base of a ``make run``'s results
by the workflow's entry point :func:`dronego.planner.run.run_planner`, with the run's config
(or ``--time-limit``, the solver seconds of a base, shared by its problems as in the workflow;
``--iteration-limit``): per base and problem the coverage (measured on the field), the
solver's claimed coverage, the tight bound and gap, the preparation and solver times, against
the walk's best feasible single route and greedy fleet set of the same run (experiment
``planner.compare_experiment``). Targets: at least 5x the walk's best single route at every
base, at least 7x the walk's fleet set on average over the bases.

``campaign``: the two ways to plan the planner's candidate sorties of a base for the campaign
(docs/model.md section 10), ``joint`` and ``sequential``, on every base of a ``make run``'s
results by the entry point :func:`dronego.campaign.run.run_sorties`, with the run's config (or
``--time-limit``, the solver seconds of a base): per base and method the wall time, the
candidates and the importance of their union (and that per second), and the campaign of the
base's drones flying that pool alone (:func:`dronego.campaign.run.fly_campaign`): the share of
the base's reach filmed in ``campaign.hours`` and the hours to each target share.

``missions``: the flight tracks of walk routes (docs/model.md, "Missions") on the field of
``--results`` (else built from the mirror) from base 1, K = 8 and K = 12, with the default
``missions`` settings: per K the route cells (one waypoint each before simplification) and the
track's waypoints and mission items (median, 90th percentile, largest; also for the routes
of at least 100 cells), the plans over
``missions.max_items`` before and after, the lowest clearance, and the time per
:func:`dronego.export.flight.flight_track` call.

Both read the run from ``--results`` (default ``<root>/results``) and its config from
``--config`` (default ``<results>/report/config.yaml``, else ``<root>/config/config.yaml``),
and write their plans to ``--out`` (default a temporary folder, removed afterwards).

``packing``: every cargo-bay decision of the default config (targets: all under 10 s in
total) and one container per base (target: each under 60 s). The containers are those of
``--results`` (``results/``) when ``make run`` has produced them, else the paper's three
configurations.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

import pandas as pd

from dronego.config import resolve_experiments
from dronego.data.destinations import read_destinations
from dronego.fleet.cargo import cargo_bay_plans
from dronego.fleet.container import pack_base_containers
from dronego.fleet.ranges import compute_ranges
from dronego.fleet.tables import read_fleet_folder

ROOT = Path(__file__).resolve().parents[2]

# The paper's container configurations (its table 3): base, drones, destinations.
PAPER_BASES = [
    (1, {"B": 4, "H": 2}, ["HPA"]),
    (2, {"B": 2, "C": 2, "H": 2}, ["HIMA", "HPS", "PRCH"]),
    (3, {"B": 2, "H": 2}, ["CMC"]),
]


def bench_packing(root: Path, results: Path, repeat: int) -> None:
    """Time the cargo-bay decisions and the container packings, and print the figures."""
    fleet = read_fleet_folder(root / "config" / "fleet")
    destinations = read_destinations(root / "config" / "destinations.csv")
    ranges = compute_ranges(destinations, fleet, 1.3)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        plans, _ = cargo_bay_plans(destinations, fleet, ranges)
        times.append(time.perf_counter() - start)
    print(
        f"cargo bays: {len(plans)} (destination, drone) decisions, "
        f"{int(plans['feasible'].sum())} feasible; all decisions in {min(times):.4f} s "
        f"(best of {repeat}; target < 10 s)"
    )

    fleet_csv = results / "fleet" / "fleet.csv"
    assignment_csv = results / "bases" / "base_destinations.csv"
    if fleet_csv.is_file() and assignment_csv.is_file():
        source = f"{results} (make run)"
        fleet_table = pd.read_csv(fleet_csv)
        assignment = pd.read_csv(assignment_csv)
    else:
        source = "the paper's table 3"
        fleet_table = pd.DataFrame(
            [
                {"base": b, "drone": d, "count": c}
                for b, drones, _ in PAPER_BASES
                for d, c in drones.items()
            ]
        )
        assignment = pd.DataFrame(
            [{"base": b, "destination": d} for b, _, dests in PAPER_BASES for d in dests]
        )
    print(f"containers ({source}):")
    for base in sorted(fleet_table["base"].unique()):
        start = time.perf_counter()
        summary, items, _ = pack_base_containers(
            fleet_table[fleet_table["base"] == base], assignment, destinations, fleet
        )
        elapsed = time.perf_counter() - start
        row = summary.iloc[0]
        print(
            f"  base {base}: {len(items)} boxes, fill ratio {row['fill_ratio']:.3f}, "
            f"{row['supporting_days']} supporting days (volume bound "
            f"{row['supporting_days_volume_bound']}), {elapsed:.3f} s (target < 60 s)"
        )


PAPER_BASE_1 = (18.3147, -66.8219)


def _walk_inputs(root: Path, results: Path):
    """Field, base 1 cell and settings for the walk benchmark (from ``results`` when present)."""
    import geopandas as gpd
    import yaml

    from dronego.data.field import FieldSettings, build_field, read_field
    from dronego.fleet.bases import road_cells
    from dronego.fleet.reconnaissance import base_origin
    from dronego.walk.batch import experiment_walk_settings

    config = yaml.safe_load((root / "config" / "config.yaml").read_text())
    field_path = results / "field" / "field.tif"
    if field_path.is_file():
        field, where = read_field(field_path), str(field_path)
    else:
        mirror = root / config["data"]["mirror"]
        field, _ = build_field(
            FieldSettings.from_config(config["field"], config["region"]["bbox"]),
            tiles=sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
            roads=gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg"),
            land=gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
            contours=gpd.read_file(mirror / "elevation/contours/contprl010a_contours.gpkg"),
        )
        where = f"built from {mirror}"
    bases_csv = results / "bases" / "bases.csv"
    if bases_csv.is_file():
        origin = base_origin(pd.read_csv(bases_csv), 1)
        base_from = str(bases_csv)
    else:
        cells = road_cells(field)
        x, y = field.grid.lonlat_to_xy(PAPER_BASE_1[1], PAPER_BASE_1[0])
        nearest = int(((cells["x"] - x) ** 2 + (cells["y"] - y) ** 2).idxmin())
        origin = (int(cells.loc[nearest, "row"]), int(cells.loc[nearest, "col"]))
        base_from = f"the paper's base 1 {PAPER_BASE_1} snapped to a road cell"
    fleet = read_fleet_folder(root / "config" / "fleet")
    experiment = resolve_experiments(config, run_only=False)["modified"]
    settings = experiment_walk_settings({**experiment, "K": 8}, config["walks"], fleet, "modified")
    return field, where, origin, base_from, settings, config["seed"]


def _cold_compile_seconds() -> float:
    """Seconds to compile the walk kernels in a fresh process with an empty numba cache."""
    import os
    import subprocess
    import tempfile

    code = (
        "import time, numpy as np\n"
        "from dronego.data.field import Field\n"
        "from dronego.data.grid import grid_for_bounds\n"
        "from dronego.walk.engine import WalkSettings, simulate\n"
        "g = grid_for_bounds((0, 0, 500, 500), 100, 0, 'EPSG:3857')\n"
        "z = np.zeros((5, 5), np.float32)\n"
        "f = Field(g, z, z, np.ones((5, 5), np.uint8), np.ones((5, 5), np.uint8))\n"
        "s = WalkSettings('modified', (0.5, 0.7), (0.5, 0.05), 8, 0.5, 1000.0)\n"
        "t = time.perf_counter(); simulate(f, (2, 2), s, np.arange(4), 1)\n"
        "print(time.perf_counter() - t)\n"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        out = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
    return float(out.stdout.strip().splitlines()[-1])


def bench_walks(
    root: Path, results: Path, walkers: int, reference_walkers: int, repeat: int
) -> None:
    """Time the engine on 1 thread and all cores and the plain-Python reference; print."""
    import numba
    import numpy as np

    from dronego.walk.engine import simulate

    field, where, origin, base_from, settings, seed = _walk_inputs(root, results)
    cores = numba.config.NUMBA_NUM_THREADS
    print(
        f"field: {where} ({field.grid.height} x {field.grid.width} cells); base 1 at row "
        f"{origin[0]}, column {origin[1]} ({base_from})"
    )
    print(
        f"settings: modified model, K = {settings.K}, MFD {settings.mfd_m / 1000:.2f} km, "
        f"decay {settings.decay}, seed {seed}"
    )
    print(f"compile (cold, empty numba cache): {_cold_compile_seconds():.2f} s")
    start = time.perf_counter()
    simulate(field, origin, settings, np.arange(10), seed)
    print(f"first call in this process (loads numba's cache): {time.perf_counter() - start:.2f} s")
    rates = {}
    for threads in sorted({1, cores}):
        best, moves = np.inf, 0
        for _ in range(repeat):
            start = time.perf_counter()
            result = simulate(field, origin, settings, np.arange(walkers), seed, threads=threads)
            elapsed = time.perf_counter() - start
            if elapsed < best:
                best, moves = elapsed, int(result.table["moves"].sum())
        rates[threads] = (walkers / best, moves / best)
        print(
            f"engine, {threads} thread(s): {walkers} walks in {best:.3f} s = "
            f"{walkers / best:,.0f} walks/s, {moves / best / 1e6:.2f} M accepted moves/s "
            f"({moves / best / threads / 1e6:.2f} M per core; best of {repeat})"
        )
    from dronego.analysis.learning import Elman
    from dronego.walk.steps import feature_count

    network = Elman.initial(
        feature_count(settings.K), 16, settings.K, np.random.default_rng(seed)
    )  # random weights cost as much as trained ones
    best, moves = np.inf, 0
    for _ in range(repeat):
        start = time.perf_counter()
        result = simulate(
            field, origin, settings, np.arange(walkers), seed, network=network, mix=0.5
        )
        elapsed = time.perf_counter() - start
        if elapsed < best:
            best, moves = elapsed, int(result.table["moves"].sum())
    print(
        f"engine with a learned proposal (Elman, 16 hidden units, mix 0.5), {cores} thread(s): "
        f"{walkers} walks in {best:.3f} s = {walkers / best:,.0f} walks/s, "
        f"{moves / best / 1e6:.2f} M accepted moves/s (best of {repeat})"
    )
    from dronego.walk.reference import reference_batch

    sample = simulate(field, origin, settings, np.arange(reference_walkers), seed).table
    start = time.perf_counter()
    results = reference_batch(
        field,
        origin,
        settings.K,
        sample["alpha"],
        sample["beta"],
        settings.mfd_m,
        settings.decay,
        settings.max_proposals,
        seed,
    )
    elapsed = time.perf_counter() - start
    ref_moves = sum(r[1] for r in results)
    ref_walks_rate, ref_moves_rate = reference_walkers / elapsed, ref_moves / elapsed
    print(
        f"reference (plain Python), 1 thread: {reference_walkers} walks in {elapsed:.2f} s = "
        f"{ref_walks_rate:,.1f} walks/s, {ref_moves_rate:,.0f} accepted moves/s"
    )
    one_walks, one_moves = rates[1]
    print(
        f"ratio engine / reference per core: {one_moves / ref_moves_rate:,.0f} x (accepted "
        f"moves/s), {one_walks / ref_walks_rate:,.0f} x (walks/s)"
    )
    all_walks, _ = rates[max(rates)]
    print(
        "targets: "
        f"10 000 walks on {max(rates)} cores in {10000 / all_walks:.3f} s (target <= 1 s); "
        f"{one_moves / 1e6:.2f} M accepted moves/s per core (target >= 10); "
        f"{one_moves / ref_moves_rate:,.0f} x the reference per core (target >= 500)"
    )


def bench_missions(root: Path, results: Path, walkers: int) -> None:
    """Items per plan before and after simplification, and flight_track's time; print."""
    import numpy as np

    from dronego.export.flight import MissionSettings
    from dronego.export.missions import PlanBuilder, plan_items
    from dronego.walk.engine import simulate

    field, where, origin, base_from, settings, seed = _walk_inputs(root, results)
    missions = MissionSettings()
    builder = PlanBuilder(field, missions)
    print(
        f"field: {where} ({field.grid.height} x {field.grid.width} cells); base 1 at row "
        f"{origin[0]}, column {origin[1]} ({base_from}); {missions}"
    )
    for k in (8, 12):
        walk = dataclasses.replace(settings, K=k)
        result = simulate(field, origin, walk, np.arange(walkers), seed)
        home = np.flatnonzero((result.table["outcome"] == "home").to_numpy())
        routes = [result.route(int(i)) for i in home]
        builder.track(routes[0])  # compile apart
        start = time.perf_counter()
        tracks = [builder.track(r) for r in routes]
        elapsed = time.perf_counter() - start
        before = np.array([plan_items(len(r)) for r in routes])
        after = np.array([plan_items(len(t.cells)) for t in tracks])
        cells = np.array([len(r) for r in routes])
        waypoints = np.array([len(t.cells) for t in tracks])
        lowest = min(t.min_clearance_m for t in tracks)

        def spread(values):
            return (
                f"median {np.median(values):g}, p90 {np.percentile(values, 90):g}, "
                f"max {values.max()}"
            )

        print(
            f"K = {k}: {len(routes)} feasible routes of {walkers} walks; route cells "
            f"{spread(cells)}; track waypoints {spread(waypoints)}; items before "
            f"{spread(before)}, after {spread(after)}; plans over {missions.max_items} items "
            f"before {(before > missions.max_items).sum()}, after "
            f"{(after > missions.max_items).sum()}; lowest clearance {lowest:.1f} m; "
            f"{1e3 * elapsed / len(routes):.3f} ms per flight_track"
        )
        long = cells >= 100
        if long.any():
            print(
                f"K = {k}, the {long.sum()} routes of at least 100 cells: items before "
                f"{spread(before[long])}, after {spread(after[long])}; waypoints / cells "
                f"{waypoints[long].sum() / cells[long].sum():.2f}"
            )


def _run_config(results: Path, config: Path | None, root: Path) -> dict:
    """The config of the run in ``results``: ``config`` when given, else the run's snapshot
    (``<results>/report/config.yaml``) when present, else ``<root>/config/config.yaml``."""
    import yaml

    if config is None:
        snapshot = results / "report" / "config.yaml"
        config = snapshot if snapshot.is_file() else root / "config" / "config.yaml"
    return yaml.safe_load(config.read_text())


def _needed(paths: dict[str, Path], what: str) -> None:
    """Exit naming the files of ``paths`` that are missing."""
    missing = [f"{name} ({path})" for name, path in paths.items() if not path.is_file()]
    if missing:
        raise SystemExit(f"{what}: run `make run` first; missing " + ", ".join(missing))


def _out_folder(out: Path | None):
    """``out`` (created) or a temporary folder removed afterwards, as a context manager."""
    import contextlib
    import tempfile

    if out is None:
        return tempfile.TemporaryDirectory(prefix="dronego-bench-")
    out.mkdir(parents=True, exist_ok=True)
    return contextlib.nullcontext(str(out))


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

    config = _run_config(results, config_path, root)
    planner = config["planner"]
    experiment = planner["compare_experiment"]
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
        "walk summary": results / f"walks/{experiment}/summary.csv",
        "walk fleet routes": results / f"combine/{experiment}/fleet_routes.csv",
    }
    _needed(needed, "the planner benchmark compares with a run's walks")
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
    with _out_folder(out) as folder:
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
    from dronego.fleet.reconnaissance import base_drones, base_origin

    config = _run_config(results, config_path, root)
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
    }
    _needed(needed, "the campaign benchmark")
    campaign = dict(config["campaign"])
    if time_limit_s is not None:
        campaign["time_limit_s"] = time_limit_s
    field = read_field(needed["field"])
    bases = pd.read_csv(needed["bases"])
    fleet_table = pd.read_csv(needed["fleet"])
    fleet = read_fleet_folder(root / "config" / "fleet")
    settings = SortieSettings.from_config(
        campaign, config["planner"], config["walks"]["mfd_km"], fleet, config["seed"]
    )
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
    with _out_folder(out) as folder:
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


def _run_options(parser: argparse.ArgumentParser) -> None:
    """The options naming a run's files: its results, its config and where to write."""
    parser.add_argument(
        "--results", type=Path, default=None, help="the run's results folder (<root>/results)"
    )
    parser.add_argument(
        "--config",
        type=Path,
        default=None,
        help="the run's config (<results>/report/config.yaml, else <root>/config/config.yaml)",
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="where to write the plans (a temporary folder)"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m dronego.bench",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)
    packing = sub.add_parser("packing", help="cargo-bay decisions and container packings")
    packing.add_argument("--root", type=Path, default=ROOT, help="project root")
    packing.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    packing.add_argument("--repeat", type=int, default=3, help="repetitions of the bay timing")
    walks = sub.add_parser("walks", help="walk engine on 1 and all cores vs the reference")
    walks.add_argument("--root", type=Path, default=ROOT, help="project root")
    walks.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    walks.add_argument("--walkers", type=int, default=10_000, help="walkers per timing")
    walks.add_argument(
        "--reference-walkers", type=int, default=200, help="walkers for the plain-Python reference"
    )
    walks.add_argument("--repeat", type=int, default=3, help="repetitions of each engine timing")
    planner = sub.add_parser("planner", help="planned routes of every base vs the walk")
    planner.add_argument("--root", type=Path, default=ROOT, help="project root")
    _run_options(planner)
    planner.add_argument(
        "--time-limit", type=float, default=None, help="solver seconds per base (config)"
    )
    planner.add_argument(
        "--iteration-limit", type=int, default=None, help="solver iterations per problem"
    )
    campaign = sub.add_parser(
        "campaign", help="the campaign's candidate sorties: joint vs sequential"
    )
    campaign.add_argument("--root", type=Path, default=ROOT, help="project root")
    _run_options(campaign)
    campaign.add_argument(
        "--time-limit", type=float, default=None, help="solver seconds per base (config)"
    )
    campaign.add_argument(
        "--methods", nargs="+", default=["joint", "sequential"], help="methods to compare"
    )
    missions = sub.add_parser("missions", help="flight tracks of walk routes: items, time")
    missions.add_argument("--root", type=Path, default=ROOT, help="project root")
    missions.add_argument(
        "--results", type=Path, default=None, help="a run's results folder (<root>/results)"
    )
    missions.add_argument("--walkers", type=int, default=2000, help="walks per K")
    args = parser.parse_args(argv)
    results = args.results or args.root / "results"
    if args.command == "packing":
        bench_packing(args.root, results, args.repeat)
    elif args.command == "walks":
        bench_walks(
            args.root,
            results,
            args.walkers,
            args.reference_walkers,
            args.repeat,
        )
    elif args.command == "planner":
        bench_planner(
            args.root,
            results,
            args.config,
            args.out,
            args.time_limit,
            args.iteration_limit,
        )
    elif args.command == "missions":
        bench_missions(args.root, results, args.walkers)
    elif args.command == "campaign":
        bench_campaign(
            args.root,
            results,
            args.config,
            args.out,
            args.time_limit,
            args.methods,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
