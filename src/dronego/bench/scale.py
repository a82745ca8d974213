"""The planner on larger problems (``python -m dronego.bench planner-scale``, issue 22 item 4):
a base with twice the MFD (four times the area in reach) and the default MFD on a field of
50 m cells. Per case it first counts the clients (the land graph and reach, cheap) and
estimates the dense distance matrices' peak memory (:func:`dronego.bench.figures.dense_peak_bytes`);
a case whose estimate fits the memory cap is then planned by the workflow's functions in a
child process whose address space is capped, which reports its times, peak memory and
coverage against the bound."""

from __future__ import annotations

import json
import math
import resource
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pandas as pd

from dronego.bench.figures import (
    STAGE_BYTES,
    clients_fitting,
    dense_peak_bytes,
    machine_load,
)

GIB = 2**30
#: Memory (bytes) a case needs beside its dense matrices: the interpreter, numba, the field,
#: the land graph and lattice (0.40 to 0.57 GiB measured: the peak resident memory less the
#: dense estimate, at 1 338 to 6 675 clients), with room to spare.
OVERHEAD_BYTES = 1 * GIB


#: The cases of a base: today's problem (the run's field and budget), twice the budget (the
#: MFD: four times the area in reach) and the run's budget on the fine field.
CASES = ("today", "2x-mfd", "fine")


def count_clients(field, origin: tuple[int, int], budget_m: float) -> int:
    """The clients :func:`dronego.planner.plan.prepare` would give the solver: road cells
    other than the base with an over-land round trip within ``budget_m`` metres."""
    import numpy as np

    from dronego.routes.graph import land_graph

    graph = land_graph(field, origin, budget_m)
    reach = 2 * graph.from_base <= budget_m
    return int(((graph.importance > 0) & reach & (np.arange(len(reach)) != graph.base)).sum())


def base_bbox(lon: float, lat: float, radius_m: float) -> tuple[float, float, float, float]:
    """A lon/lat box (west, south, east, north; degrees) holding every point within
    ``radius_m`` metres of (``lon``, ``lat``), with 10 % to spare (a sphere of 6 371 km)."""
    metres_per_degree = math.pi * 6_371_000.0 / 180.0
    dlat = 1.1 * radius_m / metres_per_degree
    dlon = dlat / math.cos(math.radians(lat))
    return (lon - dlon, lat - dlat, lon + dlon, lat + dlat)


def fine_field(root: Path, config: dict, bbox, cell_size_m: float, path: Path) -> Path:
    """The field of ``bbox`` on ``cell_size_m`` cells built from the data mirror with the
    config's field settings, written to ``path`` (kept: an existing file is reused)."""
    if path.is_file():
        return path
    import geopandas as gpd

    from dronego.data.field import FieldSettings, build_field, write_field

    mirror = (root / config["data"]["mirror"]).resolve()
    settings = replace(
        FieldSettings.from_config(config["field"], config["region"]["bbox"]),
        bbox=tuple(bbox),
        cell_size_m=float(cell_size_m),
    )
    field, _ = build_field(
        settings,
        tiles=sorted((mirror / "elevation/srtm1").glob("*.hgt.zip")),
        roads=gpd.read_file(mirror / "roads/osm/pr_osm_highways_2024.gpkg"),
        land=gpd.read_file(mirror / "land/pr_osm_island.gpkg"),
        contours=gpd.read_file(mirror / "elevation/contours/contprl010a_contours.gpkg"),
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    write_field(field, path)
    return path


def base_cell(field, x: float, y: float) -> tuple[int, int]:
    """The road cell on land nearest the point (``x``, ``y``) (m, the field's CRS): where a
    base of a coarser field sits on this one."""
    from dronego.fleet.bases import road_cells

    cells = road_cells(field)
    nearest = int(((cells["x"] - x) ** 2 + (cells["y"] - y) ** 2).idxmin())
    return int(cells.loc[nearest, "row"]), int(cells.loc[nearest, "col"])


def _peak_gib() -> float:
    """This process's peak resident memory so far (GiB; ru_maxrss is in KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20


def plan_case(
    field_path: Path,
    origin: tuple[int, int],
    budget_m: float,
    routes: int,
    time_limit_s: float,
    iteration_limit: int | None,
    seed: int,
) -> dict:
    """Plan one case as the workflow does (:func:`~dronego.planner.plan.prepare`,
    :func:`~dronego.planner.plan.plan_base`, the nested bound) and return its figures: clients,
    seconds (distances, the solver's, the rest of planning: starts, flying, neighbourhood;
    bounds), peak memory (GiB) after each stage, coverage, bound and gap per problem."""
    from dronego.data.field import read_field
    from dronego.planner.bound import gap, nested_bound
    from dronego.planner.plan import PlannerSettings, plan_base, prepare

    settings = PlannerSettings(
        budget_m=budget_m, time_limit_s=time_limit_s, iteration_limit=iteration_limit, seed=seed
    )
    field = read_field(field_path)
    figures: dict = {"cell_m": float(field.grid.cell_size), "peak_field_gib": _peak_gib()}
    prepared = prepare(field, origin, settings)
    figures.update(
        clients=prepared.clients, distances_s=prepared.prepare_s, peak_prepare_gib=_peak_gib()
    )
    start = time.perf_counter()
    problems = plan_base(prepared, routes, settings)
    planning_s = time.perf_counter() - start
    solver_s = sum(p.wall_s for p in {id(p): p for p in problems.values()}.values())
    figures.update(solver_s=solver_s, start_s=planning_s - solver_s, peak_plan_gib=_peak_gib())
    start = time.perf_counter()
    for problem, planned in problems.items():
        n = 1 if problem == "single" else routes
        bound = nested_bound(prepared.graph, budget_m, n)
        figures[problem] = {
            "coverage": planned.set_coverage,
            "start": planned.start_coverage,
            "bound": bound,
            "gap": gap(planned.set_coverage, bound),
            "iterations": planned.iterations,
        }
    figures.update(bound_s=time.perf_counter() - start, peak_gib=_peak_gib())
    return figures


def _child() -> None:
    """Entry point of the capped child process: arguments as JSON on stdin, figures as JSON
    on the last line of stdout."""
    args = json.loads(sys.stdin.read())
    args["field_path"] = Path(args["field_path"])
    args["origin"] = tuple(args["origin"])
    print(json.dumps(plan_case(**args)))


def run_capped(args: dict, cap_bytes: int, timeout_s: float) -> dict:
    """:func:`plan_case` in a child process whose address space is capped at ``cap_bytes``
    (RLIMIT_AS); its figures, or ``{"error": ...}`` when it failed or ran out of memory."""

    def cap() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (cap_bytes, cap_bytes))

    code = "from dronego.bench.scale import _child; _child()"
    try:
        done = subprocess.run(
            [sys.executable, "-c", code],
            input=json.dumps({**args, "field_path": str(args["field_path"])}),
            capture_output=True,
            text=True,
            preexec_fn=cap,
            timeout=timeout_s,
        )
    except subprocess.TimeoutExpired:
        return {"error": f"over {timeout_s:g} s"}
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["?"])[-1]
        return {"error": f"exit {done.returncode}: {last}"}
    return json.loads(done.stdout.strip().splitlines()[-1])


def bench_planner_scale(
    root: Path,
    results: Path,
    config_path: Path | None,
    out: Path,
    bases: list[int] | None,
    run_bases: list[int],
    cell_size_m: float,
    time_limit_s: float | None,
    iteration_limit: int | None,
    cap_gib: float,
    cases: tuple[str, ...] = CASES,
) -> None:
    """Count, estimate and (where the estimate fits ``cap_gib``) plan the larger cases of
    every base of ``bases`` (default: all of the run's) whose number is in ``run_bases``;
    the fine fields are built into ``out`` and reused from there."""
    from dronego.bench.runs import needed_files, run_config
    from dronego.data.field import read_field
    from dronego.fleet.reconnaissance import base_drones, base_origin
    from dronego.fleet.tables import read_fleet_folder
    from dronego.planner.plan import PlannerSettings

    config = run_config(results, config_path, root)
    needed = {
        "field": results / "field/field.tif",
        "bases": results / "bases/bases.csv",
        "fleet": results / "fleet/fleet.csv",
    }
    needed_files(needed, "the planner-scale benchmark")
    fleet = read_fleet_folder(root / "config" / "fleet")
    planner = config["planner"]
    overrides = {} if time_limit_s is None else {"time_limit_s": time_limit_s}
    settings = PlannerSettings.from_config(
        planner, config["walks"]["mfd_km"], fleet, config["seed"], **overrides
    )
    table = pd.read_csv(needed["bases"])
    fleet_table = pd.read_csv(needed["fleet"])
    field = read_field(needed["field"])
    cap = int(cap_gib * GIB)
    budget = settings.budget_m
    print(
        f"planner-scale on {results}: routes <= {budget / 1000:.2f} km today; solver "
        + (
            f"{iteration_limit} iterations per problem"
            if iteration_limit
            else f"{settings.time_limit_s:g} s per base"
        )
        + f"; cases run under a {cap_gib:g} GiB address-space cap; {machine_load()}"
    )
    print(
        f"dense matrices: {max(STAGE_BYTES.values())} bytes per client pair at the peak "
        f"({', '.join(f'{k} {v}' for k, v in STAGE_BYTES.items())}); 24 GB hold "
        f"{clients_fitting(24e9):,} clients, the cap less {OVERHEAD_BYTES / GIB:g} GiB "
        f"{clients_fitting(cap - OVERHEAD_BYTES):,}"
    )
    print(
        f"{'base':>4} {'case':>8} {'cell m':>6} {'km':>6} {'clients':>7} {'est GiB':>7} "
        f"{'dist s':>6} {'start s':>7} {'solve s':>7} {'bound s':>7} {'peak GiB':>8} "
        f"{'single (start, bound, gap)':>28} {'fleet (start, bound, gap)':>28}"
    )
    for base in bases or [int(b) for b in table["base"]]:
        row = table.set_index("base").loc[base]
        origin = base_origin(table, base)
        routes = base_drones(fleet_table, base, settings.routes)
        fine = out / f"field_{cell_size_m:g}m_base{base}.tif"
        chosen = {
            "today": ("today", needed["field"], origin, budget),
            "2x-mfd": ("2x MFD", needed["field"], origin, 2 * budget),
            "fine": (f"{cell_size_m:g} m", fine, None, budget),
        }
        for name, path, where, budget_m in (chosen[case] for case in cases):
            if where is None:
                if base not in run_bases and not path.is_file():
                    print(f"{base:>4} {name:>8}  (field not built: base not in --run-bases)")
                    continue
                lonlat = (float(row["lon"]), float(row["lat"]))
                start = time.perf_counter()
                fine_field(root, config, base_bbox(*lonlat, budget_m / 2), cell_size_m, path)
                built = read_field(path)
                where = base_cell(built, float(row["x"]), float(row["y"]))
                clients = count_clients(built, where, budget_m)
                cell_m = float(built.grid.cell_size)
                took = time.perf_counter() - start
                print(f"       ({name} field of base {base}: {path}, {took:.0f} s)")
            else:
                clients = count_clients(field, where, budget_m)
                cell_m = float(field.grid.cell_size)
            estimate = dense_peak_bytes(clients)
            lead = (
                f"{base:>4} {name:>8} {cell_m:>6g} {budget_m / 1000:>6.1f} {clients:>7} "
                f"{estimate / GIB:>7.2f}"
            )
            if base not in run_bases:
                print(f"{lead}  (estimate only: base not in --run-bases)")
                continue
            if estimate + OVERHEAD_BYTES > cap:
                more = f"estimate + {OVERHEAD_BYTES / GIB:g} GiB > {cap_gib:g} GiB cap"
                print(f"{lead}  (not run: {more})")
                continue
            args = {
                "field_path": path,
                "origin": list(where),
                "budget_m": budget_m,
                "routes": routes,
                "time_limit_s": settings.time_limit_s,
                "iteration_limit": iteration_limit,
                "seed": settings.seed,
            }
            got = run_capped(args, cap, timeout_s=600 + 20 * settings.time_limit_s)
            if "error" in got:
                print(f"{lead}  failed: {got['error']}")
                continue
            problems = " ".join(
                f"{p['coverage']:>7.1f} ({p['start']:.1f}, {p['bound']:.1f}, {p['gap']:.2f})".rjust(
                    28
                )
                for p in (got["single"], got["fleet"])
            )
            print(
                f"{lead} {got['distances_s']:>6.1f} {got['start_s']:>7.1f} {got['solver_s']:>7.1f} "
                f"{got['bound_s']:>7.1f} {got['peak_gib']:>8.2f} {problems}"
            )
    print(f"({machine_load()} at the end)")
