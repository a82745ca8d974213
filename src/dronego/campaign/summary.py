"""The campaigns side by side (results/campaign/summary.csv): per source and scope, the share
filmed before the campaign and at the horizon, and the hours (from campaign.start) and local
clock times to each target share, with the hours the same campaign takes without the medical
deliveries that share its drones (docs/model.md section 13)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from dronego.campaign.daylight import Clock
from dronego.campaign.schedule import hours_to


def target_column(target: float) -> str:
    """The summary column of the hours to a target share, e.g. ``hours_to_95``."""
    return f"hours_to_{100 * target:g}".replace(".", "_")


def no_deliveries_column(target: float) -> str:
    """The summary column of the hours to a target share of the campaign flown without the
    deliveries, e.g. ``hours_to_95_no_deliveries``."""
    return f"{target_column(target)}_no_deliveries"


def clock_column(target: float) -> str:
    """The summary column of the local clock time a target share is reached, e.g.
    ``clock_to_95``."""
    return target_column(target).replace("hours_to", "clock_to")


def campaign_summary(
    schedules: pd.DataFrame,
    curves: pd.DataFrame,
    targets: Sequence[float],
    hours: float,
    clock: Clock | None = None,
    curves_no_deliveries: pd.DataFrame | None = None,
) -> pd.DataFrame:
    """One row per (source, scope) of the curves (results/campaign/{source}/curve.csv, with
    ``source``): the scope's road importance, the sorties flown (from the scope's base, or
    all), their km, the share filmed before the campaign (``share_filmed_before``, the curve's
    point at 0 h), the share filmed by ``hours``, the share all the source's candidates
    together film (``pool_share``, the ceiling of any campaign flying them) and the hours
    from the start to each of ``targets`` (NaN: not reached within the horizon), with their
    local ISO 8601 time ``clock_to_<t>`` when a ``clock`` is given (empty: not reached);
    ``hours_ratio_<t>``: this source's hours over the planner's for the same scope and target
    (NaN when either did not reach it). With ``curves_no_deliveries`` (the curves of the
    campaigns flown without the deliveries, results/campaign/{source}/curve_no_deliveries.csv,
    with ``source``), each hours column ``hours_to_<t>`` has beside it
    ``hours_to_<t>_no_deliveries``, the same figure without them (NaN: not reached, or no such
    curve for the source and scope)."""
    rows = []
    for (source, scope), curve in curves.groupby(["source", "scope"], sort=False):
        sorties = schedules[schedules["source"] == source]
        if scope.startswith("base "):
            sorties = sorties[sorties["base"] == int(scope.removeprefix("base "))]
        row = {
            "source": source,
            "scope": scope,
            "importance": float(curve["total"].iloc[0]),
            "sorties": len(sorties),
            "flown_km": float(sorties["length_km"].sum()),
            "hours": float(hours),
            "share_filmed_before": float(
                curve.sort_values("hours", kind="stable")["share"].iloc[0]
            ),
            "share": float(curve.loc[curve["hours"] <= hours + 1e-9, "share"].max()),
            "pool_share": float(curve["pool_share"].iloc[0]),
        }
        alone = None
        if curves_no_deliveries is not None:
            alone = curves_no_deliveries[curves_no_deliveries["source"] == source]
        for target in targets:
            row[target_column(target)] = hours_to(curve, scope, target)
            if alone is not None:
                row[no_deliveries_column(target)] = hours_to(alone, scope, target)
        if clock is not None:
            for target in targets:
                row[clock_column(target)] = clock.iso(row[target_column(target)])
        rows.append(row)
    summary = pd.DataFrame(rows)
    planner = summary[summary["source"] == "planner"].set_index("scope")
    for target in targets:
        column = target_column(target)
        reference = summary["scope"].map(planner[column]) if len(planner) else np.nan
        summary[column.replace("hours_to", "hours_ratio")] = summary[column] / reference
    return summary


def first_day(schedule: pd.DataFrame, windows: pd.DataFrame) -> pd.DataFrame:
    """The sorties of a schedule (results/campaign/{source}/schedule.csv) that take off on the
    campaign's first flying day: within its first flying window (windows.csv, ``start_h`` and
    ``end_h`` in hours from campaign.start), and within 24 h of that window's start when the
    window is longer (round the clock, ``campaign.windows: null``). Sorted by take-off, then
    base and drone; the index is reset. An empty schedule or no window gives no rows."""
    if schedule.empty or windows.empty:
        return schedule.iloc[:0].reset_index(drop=True)
    first = windows.sort_values("start_h", kind="stable").iloc[0]
    start, end = float(first["start_h"]), float(first["end_h"])
    end = min(end, start + 24.0)
    taken = schedule[(schedule["takeoff_h"] >= start - 1e-9) & (schedule["takeoff_h"] < end)]
    return taken.sort_values(["takeoff_h", "base", "drone"], kind="stable").reset_index(drop=True)
