"""Benchmark of the delivery stage (``python -m dronego.bench delivery``, docs/model.md section
13): the paths as flown from every road cell to each destination (the bases stage computes
only those of the cells within reach of some drone, :func:`dronego.fleet.bases.flown_distances`,
and logs their time), each base's path to each of its destinations, and the whole stage by
its entry point :func:`dronego.delivery.run.run_deliveries`, on a finished run's results."""

from __future__ import annotations

import os
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pandas as pd

from dronego.bench.runs import needed_files, out_folder, run_config
from dronego.data.destinations import locate_destinations, read_destinations
from dronego.data.field import read_field
from dronego.delivery.run import DeliveryOutputs, run_deliveries
from dronego.delivery.settings import DeliverySettings
from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.bases import road_cells
from dronego.fleet.tables import read_fleet_folder
from dronego.routes.flown import FlownPaths


def bench_delivery(root: Path, results: Path, config_path: Path | None, out: Path | None) -> None:
    """Time the paths as flown and the delivery stage on the run in ``results`` and print the
    figures (seconds on this machine, with its load average and cores)."""
    config = run_config(results, config_path, root)
    files = {
        "field": results / "field" / "field.tif",
        "bases": results / "bases" / "bases.csv",
        "assignment": results / "bases" / "base_destinations.csv",
        "fleet": results / "fleet" / "fleet.csv",
        "splits": results / "fleet" / "load_splits.csv",
        "containers": results / "containers" / "containers.csv",
    }
    needed_files(files, "bench delivery")
    fleet = read_fleet_folder(root / "config" / "fleet")
    reach = BaseSettings.from_config(config)
    settings = DeliverySettings.from_config(
        reach=asdict(reach),
        delivery=config["delivery"],
        campaign=config["campaign"],
        missions=config["missions"],
        spares_factor=config["fleet"]["spares_factor"],
        bbox=config["region"]["bbox"],
        fleet=fleet,
    )
    field = read_field(files["field"])
    destinations_csv = root / config["destinations"]
    destinations = locate_destinations(
        read_destinations(destinations_csv), field.grid, field.land, no_fly=field.no_fly
    )
    load = os.getloadavg()[0]
    print(
        f"delivery bench on {results}: {os.cpu_count()} cores, load average {load:.2f}, "
        f"delivery.path {reach.path}"
    )
    roads = road_cells(field)
    width = field.grid.width
    starts = roads["row"].to_numpy(np.int64) * width + roads["col"].to_numpy(np.int64)
    FlownPaths(field, int(starts[0]), reach.missions()).lengths_km(starts[:2])  # compile
    for _, d in destinations.iterrows():
        paths = FlownPaths(field, int(d["row"]) * width + int(d["col"]), reach.missions())
        start = time.perf_counter()
        km = paths.lengths_km(starts)
        elapsed = time.perf_counter() - start
        print(
            f"  {d['id']}: paths as flown from all {len(starts)} road cells in {elapsed:.2f} s "
            f"({1e6 * elapsed / len(starts):.0f} us each; median {np.median(km):.1f} km, "
            f"{paths.detours} round a zone)"
        )
    bases = pd.read_csv(files["bases"]).set_index("base")
    assignment = pd.read_csv(files["assignment"])
    by_id = destinations.set_index("id")
    for r in assignment.itertuples():
        b = bases.loc[r.base]
        dest = by_id.loc[r.destination]
        paths = FlownPaths(field, int(dest["row"]) * width + int(dest["col"]), settings.missions)
        start = time.perf_counter()
        track = paths.track(int(b["row"]) * width + int(b["col"]))
        elapsed = time.perf_counter() - start
        print(
            f"  base {r.base} -> {r.destination}: {track.length_m / 1000:.2f} km as flown "
            f"(straight {getattr(r, 'straight_km', float('nan')):.2f} km), "
            f"{len(track.cells)} waypoints, lowest clearance {track.min_clearance_m:.1f} m, "
            f"{1000 * elapsed:.1f} ms"
        )
    with out_folder(out) as folder:
        folder = Path(folder)
        start = time.perf_counter()
        schedule, _ = run_deliveries(
            files["field"],
            files["bases"],
            files["assignment"],
            files["fleet"],
            files["splits"],
            files["containers"],
            destinations_csv,
            fleet,
            settings,
            DeliveryOutputs(
                folder / "schedule.csv",
                folder / "summary.csv",
                folder / "paths.geojson",
                folder / "paths.kml",
                folder / "missions",
            ),
            no_fly=root / config["field"]["no_fly"] if config["field"]["no_fly"] else None,
        )
        elapsed = time.perf_counter() - start
    print(
        f"the delivery stage (run_deliveries): {len(schedule)} sorties in {elapsed:.2f} s "
        "(target: at most 30 s added to the default run with the bases' paths above)"
    )
