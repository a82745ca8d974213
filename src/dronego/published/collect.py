"""The figures the documentation publishes, read from one run's results folder.

:func:`collect_figures` turns the result files of a run (``make reproduce``: config/reproduce.yaml,
iteration limits, so every figure repeats exactly) into one JSON-ready mapping of small tables
(lists of rows), rounded to the digits the documents print. ``docs/results.json`` holds the
mapping of the Puerto Rico reproducible run; :mod:`dronego.published.render` makes the tables
of docs/results.md and the README's headline table from it, so the documents cannot drift from
the figures.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from dronego.errors import InputDataError
from dronego.files import StrPath

#: The campaign's targets whose hours are published (shares of the road importance in reach).
TARGETS = (50, 80, 95)


def _rows(table: pd.DataFrame, digits: Mapping[str, int] | None = None) -> list[dict[str, Any]]:
    """The rows of ``table`` as plain dicts, each column in ``digits`` rounded to its digits;
    missing values become None (JSON null)."""
    table = table.copy()
    for column, n in (digits or {}).items():
        table[column] = table[column].astype(float).round(n)
    return json.loads(table.to_json(orient="records"))


def _read(results: Path, name: str) -> pd.DataFrame:
    path = results / name
    if not path.is_file():
        raise InputDataError(f"{path}: result file missing (run the workflow first)")
    return pd.read_csv(path)


def field_figures(results: Path) -> dict[str, Any]:
    """The field's size, land, roads and elevation sources (results/field/summary.json)."""
    path = results / "field" / "summary.json"
    if not path.is_file():
        raise InputDataError(f"{path}: result file missing (run the workflow first)")
    summary = json.loads(path.read_text())
    agreement = summary.get("contours_vs_dem") or {}
    return {
        "rows": summary["shape"]["rows"],
        "columns": summary["shape"]["columns"],
        "cell_size_m": summary["cell_size_m"],
        "land_cells": summary["land_cells"],
        "land_area_km2": summary["land_area_km2"],
        "road_cells": summary["road_cells"],
        "elevation_min_m": summary["elevation_m"]["min"],
        "elevation_max_m": summary["elevation_m"]["max"],
        "sources": summary["elevation_source_share"],
        "contours_vs_dem": {k: agreement[k] for k in ("bias_m", "rmse_m", "correlation")}
        if agreement
        else None,
    }


def bases_figures(results: Path) -> dict[str, Any]:
    """Bases, destinations and containers (results/bases, results/containers)."""
    bases = _read(results, "bases/bases.csv")
    destinations = _read(results, "bases/base_destinations.csv")
    containers = _read(results, "containers/containers.csv")
    drones = [c for c in containers.columns if c.startswith("drone_")]
    containers["drones"] = containers[drones].apply(
        lambda r: ", ".join(f"{int(v)} {c[6:]}" for c, v in r.items() if v == v and v > 0), axis=1
    )
    return {
        "k": int(bases["k"].iloc[0]),
        "bases": _rows(
            bases[["base", "lat", "lon", "delivery_drone", "destinations", "worst_margin_km"]],
            {"lat": 4, "lon": 4, "worst_margin_km": 2},
        ),
        "destinations": _rows(
            destinations[
                [
                    "destination",
                    "base",
                    "distance_km",
                    "straight_km",
                    "delivery_drone",
                    "sorties",
                    "margin_round_trip_km",
                    "status",
                ]
            ],
            {"distance_km": 2, "straight_km": 2, "margin_round_trip_km": 2},
        ),
        "containers": _rows(
            containers[["base", "drones", "MED1", "MED2", "MED3", "fill_ratio", "supporting_days"]],
            {"fill_ratio": 3},
        ),
    }


def delivery_figures(results: Path) -> list[dict[str, Any]]:
    """Per base: the deliveries of the first day and the stock (results/delivery/summary.csv)."""
    summary = _read(results, "delivery/summary.csv")
    first = summary[summary["day"] == summary["day"].min()]
    days = summary.groupby("base")["sorties"].sum().rename("sorties_all_days")
    table = first.merge(days, on="base")
    return _rows(
        table[
            [
                "base",
                "delivery_drone",
                "shared",
                "sorties",
                "sorties_all_days",
                "first_takeoff_local",
                "latest_landing_local",
                "surge_multiple",
                "supporting_days",
                "stock_out_date",
            ]
        ]
    )


def walk_figures(results: Path) -> list[dict[str, Any]]:
    """Per walk experiment and base: walkers, the feasible share and the coverage of the routes
    that come home (results/walks/{experiment}/summary.csv)."""
    tables = [pd.read_csv(p) for p in sorted((results / "walks").glob("*/summary.csv"))]
    if not tables:
        raise InputDataError(f"{results / 'walks'}: no experiment summary (run the workflow)")
    table = pd.concat(tables, ignore_index=True)
    return _rows(
        table[
            [
                "experiment",
                "base",
                "walkers",
                "feasible_share",
                "feasible_routes",
                "mean_coverage_feasible",
                "best_coverage_feasible",
            ]
        ],
        {"feasible_share": 3, "mean_coverage_feasible": 1, "best_coverage_feasible": 1},
    )


def learning_figures(results: Path) -> list[dict[str, Any]]:
    """Per base: the mean coverage of the feasible routes without and with experience learning,
    the relative gain, and the paired difference of the walkers feasible in both batches with
    its 95 % interval (results/learning/comparison.csv)."""
    table = _read(results, "learning/comparison.csv")
    without = table[table["learning"] == "without"].set_index("base")
    with_ = table[table["learning"] == "with"].set_index("base")
    paired = "paired_coverage_difference_feasible"
    out = pd.DataFrame(
        {
            "base": with_.index,
            "without": without.loc[with_.index, "mean_coverage_feasible"].to_numpy(),
            "with": with_["mean_coverage_feasible"].to_numpy(),
            "difference": with_[paired].to_numpy(),
            "difference_lo": with_[f"{paired}_lo"].to_numpy(),
            "difference_hi": with_[f"{paired}_hi"].to_numpy(),
        }
    )
    out["gain"] = out["with"] / out["without"] - 1
    digits = {"without": 2, "with": 2, "difference": 2, "difference_lo": 2, "difference_hi": 2}
    return _rows(out, {**digits, "gain": 3})


def planner_figures(results: Path) -> list[dict[str, Any]]:
    """Per base and problem: the planner's coverage, the walk's on the same problem and their
    ratio (results/plans/summary.csv)."""
    table = _read(results, "plans/summary.csv")
    return _rows(
        table[
            [
                "base",
                "problem",
                "routes",
                "coverage",
                "walk_experiment",
                "walk_coverage",
                "ratio",
                "gap",
            ]
        ],
        {"coverage": 1, "walk_coverage": 1, "ratio": 2, "gap": 3},
    )


def campaign_figures(results: Path) -> list[dict[str, Any]]:
    """Per source and scope: sorties, hours to each target with and without the deliveries,
    the share filmed at the end and the share the pools could film
    (results/campaign/summary.csv)."""
    table = _read(results, "campaign/summary.csv")
    hours = [f"hours_to_{t}" for t in TARGETS]
    alone = [f"{h}_no_deliveries" for h in hours]
    return _rows(
        table[["source", "scope", "sorties", "hours", *hours, *alone, "share", "pool_share"]],
        {**dict.fromkeys(hours + alone, 1), "share": 3, "pool_share": 3},
    )


def tradeoff_figures(results: Path) -> dict[str, Any]:
    """The recommended mix per base beside the paper's fill, and the k bases compared
    (results/tradeoffs/recommendation.csv, bases_k.csv)."""
    mixes = _read(results, "tradeoffs/recommendation.csv")
    bases = _read(results, "tradeoffs/bases_k.csv")
    return {
        "recommendation": _rows(
            mixes[
                [
                    "base",
                    "mix",
                    "shipped_drones",
                    "flying_reconnaissance",
                    "paper_flying_reconnaissance",
                    "supporting_days",
                    "paper_supporting_days",
                    "target",
                    "hours_to_target",
                    "paper_hours_to_target",
                ]
            ],
            {"hours_to_target": 1, "paper_hours_to_target": 1},
        ),
        "bases_k": _rows(
            bases[
                [
                    "k",
                    "chosen",
                    "reaches_all",
                    "n_unreachable",
                    "shortfall_km",
                    "sorties",
                    "hours_to_50",
                    "hours_to_80",
                    "hours_to_95",
                    "share",
                ]
            ],
            {"shortfall_km": 2, "share": 3, **{f"hours_to_{t}": 1 for t in TARGETS}},
        ),
    }


def collect_figures(results: StrPath, run: str) -> dict[str, Any]:
    """Every published figure of the run whose results folder is ``results``; ``run`` says
    which run it is (the command, e.g. ``make reproduce``), for the documents' captions."""
    results = Path(results)
    return {
        "run": run,
        "field": field_figures(results),
        "bases": bases_figures(results),
        "deliveries": delivery_figures(results),
        "walks": walk_figures(results),
        "learning": learning_figures(results),
        "planner": planner_figures(results),
        "campaign": campaign_figures(results),
        "tradeoffs": tradeoff_figures(results),
    }
