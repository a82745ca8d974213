"""Batches of walks: an experiment's settings and the summaries of its walks."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from dronego.fleet.reconnaissance import max_flight_distance_m
from dronego.fleet.tables import Fleet
from dronego.walk.engine import WalkSettings


def experiment_walk_settings(
    experiment: Mapping[str, Any], walks: Mapping[str, Any], fleet: Fleet, name: str
) -> WalkSettings:
    """The walk settings of one resolved experiment (``experiment``: model, alpha, beta, K,
    decay) with the shared ``walks`` keys, at the MFD of
    :func:`dronego.fleet.reconnaissance.max_flight_distance_m`."""
    return WalkSettings.from_config(
        experiment, walks, max_flight_distance_m(walks.get("mfd_km"), fleet), name=name
    )


#: A feasible route with at most this many moves is trivial: it barely leaves the base
#: (docs/model.md section 8 reports their share beside the feasible share).
TRIVIAL_MOVES = 2


def summarise(walks: pd.DataFrame) -> pd.DataFrame:
    """Per experiment and base: walkers, the feasible (home) share of all walkers with a 95 %
    interval, outcome shares; of the feasible routes their number, the share that is trivial
    (at most :data:`TRIVIAL_MOVES` moves), median and mean distance (m), mean and best
    coverage; of all walkers (columns ending in ``_all``) mean moves, proposals, distance (m)
    and coverage."""
    rows = []
    for (experiment, base), group in walks.groupby(["experiment", "base"], observed=True):
        n = len(group)
        home = group["outcome"] == "home"
        share = home.mean()
        half = 1.96 * np.sqrt(share * (1 - share) / n)
        feasible = group[home]
        row = {
            "experiment": experiment,
            "base": base,
            "walkers": n,
            "feasible_share": share,
            "feasible_share_lo": max(0.0, share - half),
            "feasible_share_hi": min(1.0, share + half),
        }
        for outcome in ("home", "exhausted", "trapped", "stalled"):
            row[f"share_{outcome}"] = float((group["outcome"] == outcome).mean())
        some = len(feasible) > 0
        row.update(
            {
                "feasible_routes": len(feasible),
                "trivial_share_feasible": float((feasible["moves"] <= TRIVIAL_MOVES).mean())
                if some
                else np.nan,
                "median_distance_feasible_m": feasible["distance_m"].median() if some else np.nan,
                "mean_distance_feasible_m": feasible["distance_m"].mean() if some else np.nan,
                "mean_coverage_feasible": feasible["coverage"].mean() if some else np.nan,
                "best_coverage_feasible": feasible["coverage"].max() if some else np.nan,
                "mean_moves_all": group["moves"].mean(),
                "mean_proposals_all": group["proposals"].mean(),
                "mean_distance_all_m": group["distance_m"].mean(),
                "mean_coverage_all": group["coverage"].mean(),
            }
        )
        rows.append(row)
    return pd.DataFrame(rows)


def mfd_text(mfd_km: float | None) -> str:
    """The max flight distance in force, with its key: ``walks.mfd_km = 0.05 km`` or, when
    the key is null, the reconnaissance drone's MFD."""
    if mfd_km is None:
        return "walks.mfd_km null: the reconnaissance drone's MFD"
    return f"walks.mfd_km = {float(mfd_km):g} km"


def summary_log(summary: pd.DataFrame, mfd_km: float | None) -> list[tuple[int, str]]:
    """The log records of a :func:`summarise` table, one or two per experiment and base, as
    (logging level, text). A base with no feasible route gets its count (0) and a WARNING
    that names ``walks.mfd_km`` (``mfd_km``, km; None: null) and says what it means,
    instead of route figures: no NaN is printed."""
    records = []
    for row in summary.itertuples():
        head = (
            f"{row.experiment} base {row.base}: {row.walkers} walkers, "
            f"feasible share {row.feasible_share:.3f}"
        )
        if row.feasible_routes > 0:
            records.append(
                (
                    logging.INFO,
                    f"{head}; feasible routes: {100 * row.trivial_share_feasible:.1f} % trivial "
                    f"(<= {TRIVIAL_MOVES} moves), median distance "
                    f"{row.median_distance_feasible_m:.0f} m, mean coverage "
                    f"{row.mean_coverage_feasible:.2f}, best {row.best_coverage_feasible:.2f}",
                )
            )
            continue
        shares = ", ".join(
            f"{outcome} {100 * getattr(row, f'share_{outcome}'):.1f} %"
            for outcome in ("exhausted", "trapped", "stalled")
        )
        records.append((logging.INFO, f"{head}; 0 feasible routes"))
        records.append(
            (
                logging.WARNING,
                f"experiment {row.experiment}, base {row.base}: none of the {row.walkers} "
                f"walkers came back home within the max flight distance ({mfd_text(mfd_km)}); "
                f"outcomes: {shares}. The batch has no feasible route: the route columns of "
                "its summary (trivial share, distances, coverage of the feasible routes) are "
                "left empty and it has no best route. A max flight distance shorter than a "
                "round trip from the base does this; check walks.mfd_km, then the "
                f"experiment's walk settings (walks.experiments.{row.experiment}).",
            )
        )
    return records
