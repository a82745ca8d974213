"""Benchmark of the fleet stage: cargo-bay decisions and container packings (``python -m
dronego.bench packing``)."""

from __future__ import annotations

import time
from pathlib import Path

import pandas as pd

from dronego.data.destinations import read_destinations
from dronego.fleet.cargo import cargo_bay_plans
from dronego.fleet.container import pack_base_containers
from dronego.fleet.ranges import compute_ranges
from dronego.fleet.tables import read_fleet_folder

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
