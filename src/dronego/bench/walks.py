"""Benchmarks of the walk engine and of the flight tracks of walk routes (``python -m
dronego.bench walks`` and ``... missions``)."""

from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import pandas as pd

from dronego.config import resolve_experiments
from dronego.fleet.tables import read_fleet_folder

# The paper's base 1 (lat, lon): the walk benchmark's base when no run's bases exist.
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

    from dronego.export.missions import PlanBuilder, plan_items
    from dronego.export.settings import MissionSettings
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
