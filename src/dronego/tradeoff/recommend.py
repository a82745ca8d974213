"""The recommended container mix of each base (docs/model.md section 14): among the mixes that
keep the stock floor and reach every destination, the one that films ``tradeoff.target`` of
the base's reach soonest; ties go to the mix with the most stock (the fewest drones). With
none eligible, or none that reaches the target within the horizon, the paper's fill."""

from __future__ import annotations

import numpy as np
import pandas as pd

from dronego.errors import InputDataError
from dronego.tradeoff.evaluate import target_name

#: The columns of results/tradeoffs/recommendation.csv.
RECOMMENDATION_COLUMNS = (
    "base",
    "mix",
    "extra_drones",
    "flying_reconnaissance",
    "shipped_drones",
    "supporting_days",
    "surge_multiple",
    "target",
    "hours_to_target",
    "paper_flying_reconnaissance",
    "paper_supporting_days",
    "paper_surge_multiple",
    "paper_hours_to_target",
    "reason",
)


def _eligible(mixes: pd.DataFrame) -> pd.Series:
    """The mixes that keep the floor and whose deliveries reach every destination."""
    return mixes["keeps_floor"].astype(bool) & mixes["reaches_all"].astype(bool)


def choose_mix(mixes: pd.DataFrame, target: float, floor_days: float) -> tuple[int, str]:
    """The recommended mix of one base's ``mixes`` (rows of container_mix.csv: mix, paper,
    keeps_floor, reaches_all, supporting_days, hours_to_<target>) and why, in one sentence."""
    column = f"hours_to_{target_name(target)}"
    missing = [
        c
        for c in ("mix", "paper", "keeps_floor", "reaches_all", "supporting_days", column)
        if c not in mixes.columns
    ]
    if missing:
        raise InputDataError(f"the container mixes lack the columns {missing}")
    paper = int(mixes.loc[mixes["paper"].astype(bool), "mix"].iloc[0])
    pct = f"{100 * target:g} %"
    ok = mixes[_eligible(mixes)]
    timed = ok[np.isfinite(ok[column].to_numpy(float))]
    if ok.empty:
        return paper, (
            f"no mix keeps {floor_days:g} days of stock and reaches every destination: the "
            "paper's fill"
        )
    if timed.empty:
        return paper, (
            f"no mix that keeps {floor_days:g} days of stock and reaches every destination "
            f"films {pct} of the base's reach within the horizon: the paper's fill"
        )
    best = timed.sort_values([column, "supporting_days", "mix"], ascending=[True, False, True])
    row = best.iloc[0]
    return int(row["mix"]), (
        f"films {pct} of the base's reach soonest ({float(row[column]):.2f} h) of the "
        f"{len(ok)} mixes that keep {floor_days:g} days of stock and reach every destination"
        + (
            ", with the most stock among those as soon"
            if (timed[column] == row[column]).sum() > 1
            else ""
        )
    )


def recommend(mixes: pd.DataFrame, target: float, floor_days: float) -> pd.DataFrame:
    """results/tradeoffs/recommendation.csv: per base of ``mixes`` (container_mix.csv) the
    chosen mix (:func:`choose_mix`) beside the paper's fill (columns
    :data:`RECOMMENDATION_COLUMNS`)."""
    column = f"hours_to_{target_name(target)}"
    rows = []
    for base, own in mixes.groupby("base", sort=True):
        mix, reason = choose_mix(own, target, floor_days)
        chosen = own[own["mix"] == mix].iloc[0]
        paper = own[own["paper"].astype(bool)].iloc[0]
        rows.append(
            {
                "base": int(base),
                "mix": mix,
                "extra_drones": int(chosen["extra_drones"]),
                "flying_reconnaissance": int(chosen["flying_reconnaissance"]),
                "shipped_drones": chosen["shipped_drones"],
                "supporting_days": float(chosen["supporting_days"]),
                "surge_multiple": float(chosen["surge_multiple"]),
                "target": float(target),
                "hours_to_target": float(chosen[column]),
                "paper_flying_reconnaissance": int(paper["flying_reconnaissance"]),
                "paper_supporting_days": float(paper["supporting_days"]),
                "paper_surge_multiple": float(paper["surge_multiple"]),
                "paper_hours_to_target": float(paper[column]),
                "reason": reason,
            }
        )
    return pd.DataFrame(rows, columns=list(RECOMMENDATION_COLUMNS))


def mark_recommended(mixes: pd.DataFrame, recommendation: pd.DataFrame) -> pd.DataFrame:
    """``mixes`` with the column ``recommended`` (after ``paper``): the recommendation's mix
    of each base."""
    chosen = set(
        zip(recommendation["base"].astype(int), recommendation["mix"].astype(int), strict=True)
    )
    flags = [(int(b), int(m)) in chosen for b, m in zip(mixes["base"], mixes["mix"], strict=True)]
    out = mixes.drop(columns=["recommended"], errors="ignore")
    out.insert(int(out.columns.get_loc("paper")) + 1, "recommended", flags)
    return out
