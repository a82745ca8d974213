"""Tables and computed sentences of the report's "Campaign" section (docs/model.md section
10): results/campaign/summary.csv, the campaigns of every source side by side."""

from __future__ import annotations

import math
from collections.abc import Sequence

import pandas as pd

from dronego.campaign.summary import target_column

#: How the report names a campaign source.
SOURCE_NAMES = {"planner": "the planner's", "walk": "the walk's"}


def _listed(items: Sequence[str]) -> str:
    """'a', 'a and b', 'a, b and c'."""
    return items[0] if len(items) == 1 else f"{', '.join(items[:-1])} and {items[-1]}"


def _hours(value: float, horizon: float) -> str:
    return f"{value:.1f} h" if not math.isnan(value) else f"not reached in {horizon:g} h"


def campaign_table(summary: pd.DataFrame, targets: Sequence[float]) -> pd.DataFrame:
    """One row per scope (all bases, then each base), one column group per source: the share
    filmed within the horizon, the hours to each target share (or "not reached in <h> h"),
    the sorties and their km."""
    horizon = float(summary["hours"].iloc[0])
    rows = []
    scopes = [s for s in summary["scope"].unique() if s != "island"]
    scopes = sorted(scopes, key=lambda s: (s != "all", s))
    for scope in scopes:
        row = {"scope": "all bases" if scope == "all" else scope}
        for r in summary[summary["scope"] == scope].itertuples():
            row[f"{r.source}: filmed in {horizon:g} h"] = f"{100 * r.share:.1f} %"
            for target in targets:
                value = getattr(r, target_column(target))
                row[f"{r.source}: {100 * target:g} %"] = _hours(value, horizon)
            row[f"{r.source}: sorties"] = int(r.sorties)
            row[f"{r.source}: km flown"] = round(float(r.flown_km))
            row[f"{r.source}: all candidates film"] = f"{100 * r.pool_share:.1f} %"
        rows.append(row)
    return pd.DataFrame(rows)


def campaign_sentence(summary: pd.DataFrame, targets: Sequence[float]) -> str:
    """What each source's campaign films of the road importance within reach of all bases:
    the hours to each target (or the share reached within the horizon), and how the other
    sources compare with the planner's."""
    horizon = float(summary["hours"].iloc[0])
    rows = summary[summary["scope"] == "all"].set_index("source")
    parts = []
    for source, r in rows.iterrows():
        reached = [
            f"{100 * t:g} % in {r[target_column(t)]:.1f} h"
            for t in targets
            if not math.isnan(r[target_column(t)])
        ]
        missed = [f"{100 * t:g} %" for t in targets if math.isnan(r[target_column(t)])]
        name = SOURCE_NAMES.get(source, source)
        text = f"**{name[0].upper()}{name[1:]} campaign** ({int(r['sorties'])} sorties)"
        text += " films " + (_listed(reached) if reached else "none of the targets")
        if missed:
            text += (
                f"; {_listed(missed)} {'is' if len(missed) == 1 else 'are'} not reached in "
                f"{horizon:g} h, which ends with {100 * r['share']:.1f} % filmed"
            )
        if r["pool_share"] < max(targets) and source != "planner":
            text += (
                f" (all its candidate routes together film {100 * r['pool_share']:.1f} %, so "
                "no schedule of them reaches more)"
            )
        parts.append(text + ".")
    if "planner" in rows.index:
        for source, r in rows.drop(index="planner").iterrows():
            planner = rows.loc["planner"]
            ratio = planner["share"] / r["share"] if r["share"] > 0 else math.inf
            parts.append(
                f"In {horizon:g} h the planner's campaign films {ratio:.1f} times the share "
                f"{SOURCE_NAMES.get(source, source)} does."
            )
            for t in targets:
                a, b = planner[target_column(t)], r[target_column(t)]
                if not math.isnan(a) and not math.isnan(b):
                    parts.append(
                        f"To {100 * t:g} % it is {b / a:.1f} times faster ({a:.1f} h against "
                        f"{b:.1f} h)."
                    )
    return " ".join(parts)
