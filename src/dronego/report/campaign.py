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


def _clock(iso: str) -> str:
    """'21 Sep 12:17' from a local ISO 8601 time (the offset dropped)."""
    moment = pd.Timestamp(iso)
    return f"{moment.day} {moment.strftime('%b %H:%M')}"


def windows_sentence(windows: pd.DataFrame, hours: float) -> str:
    """When the drones may fly (results/campaign/{source}/windows.csv): the windows in local
    time and the hours of flying they leave in the horizon."""
    if windows.empty:
        return f"No flying window falls in the {hours:g} h horizon: no sortie can fly."
    flying = float((windows["end_h"] - windows["start_h"]).sum())
    start = _clock(windows["start_local"].iloc[0])
    if len(windows) == 1 and windows["start_h"].iloc[0] == 0 and windows["end_h"].iloc[0] >= hours:
        return f"The drones fly round the clock: {hours:g} h from {start}."
    spans = [
        f"{_clock(a)} to {pd.Timestamp(b).strftime('%H:%M')}"
        for a, b in zip(windows["start_local"], windows["end_local"], strict=True)
    ]
    return (
        f"Sorties take off and land inside the flying windows only ({_listed(spans)}, local "
        f"time): {flying:.1f} h of flying in the {hours:g} h from the start; the nights are "
        "shaded on the curve."
    )


def clock_sentence(summary: pd.DataFrame, targets: Sequence[float]) -> str:
    """For each source, the share filmed before the campaign (when any) and the local clock
    time each target share of the reach of all bases is reached."""
    from dronego.campaign.summary import clock_column

    rows = summary[summary["scope"] == "all"].set_index("source")
    parts = []
    for source, r in rows.iterrows():
        name = SOURCE_NAMES.get(source, source)
        before = float(r.get("share_filmed_before", 0.0) or 0.0)
        times = [
            f"{100 * t:g} % "
            + (
                "already at the start"
                if r[target_column(t)] == 0 and before >= t
                else f"at {_clock(r[clock_column(t)])}"
            )
            for t in targets
            if clock_column(t) in r and isinstance(r[clock_column(t)], str)
        ]
        text = f"{name[0].upper()}{name[1:]} campaign"
        if before > 0:
            text += f" starts from {100 * before:.1f} % filmed before (`campaign.filmed`) and"
        text += " reaches " + (_listed(times) if times else "none of the targets") + "."
        parts.append(text)
    return " ".join(parts)
