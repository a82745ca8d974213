"""Batches of walks: an experiment's settings and the summaries of its walks."""

from __future__ import annotations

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
