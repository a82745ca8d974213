"""The delivery summary (results/delivery/summary.csv, docs/model.md section 13): per base and
day, the sorties flown, drone-hours, latest landing, worst margin as flown, surge capacity and
the date the container's stock runs out."""

from __future__ import annotations

import datetime as dt
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from dronego.delivery.schedule import DeliveryDay, DeliverySortie
from dronego.delivery.surge import surge_multiple
from dronego.delivery.trips import Shortfall

#: Columns of results/delivery/summary.csv (docs/outputs.md).
SUMMARY_COLUMNS = (
    "base",
    "day",
    "date",
    "delivery_drone",
    "drones",
    "shared",
    "sorties",
    "drone_hours",
    "first_takeoff_local",
    "latest_landing_local",
    "worst_margin_km",
    "surge_multiple",
    "supporting_days",
    "stock_out_date",
    "shortfalls",
)


def stock_out_date(start: dt.datetime | None, supporting_days: float) -> str:
    """The local date (YYYY-MM-DD) the container's stock runs out: ``supporting_days`` whole
    days of demand from the date of ``start`` (campaign.start) cover that many dates, so the
    first day without is the start's date plus that many days ("" without a start or a
    finite number of days)."""
    if start is None or not np.isfinite(supporting_days):
        return ""
    return (start.date() + dt.timedelta(days=int(np.floor(supporting_days)))).isoformat()


def shortfall_text(shortfalls: Sequence[Shortfall]) -> str:
    """``"PRCH:1.23;HPS:0.40"``: destinations out of reach as flown with the km they miss by."""
    return ";".join(f"{s.destination}:{s.shortfall_km:.2f}" for s in shortfalls)


def summary_table(
    schedule: pd.DataFrame,
    days: Sequence[DeliveryDay],
    sorties: Mapping[int, Sequence[DeliverySortie]],
    drones: Mapping[int, int],
    drone_types: Mapping[int, str],
    shared: Mapping[int, bool],
    shortfalls: Mapping[int, Sequence[Shortfall]],
    supporting_days: Mapping[int, float],
    start: dt.datetime | None,
    unload_min: float,
    turnaround_min: float,
) -> pd.DataFrame:
    """One row per (base, day) (columns :data:`SUMMARY_COLUMNS`): the delivery drone type and
    how many fly, whether it is also the base's reconnaissance drone, the day's sorties and
    drone-hours (take-off to landing), its first take-off and latest landing (local), the
    worst margin as flown (km), the surge multiple of that day's windows
    (:func:`dronego.delivery.surge.surge_multiple` on the base's daily sorties), supporting
    days and stock-out date of the base's container, and the destinations out of reach."""
    rows = []
    for base in sorted(drones):
        durations = [s.out_h + unload_min / 60.0 + s.back_h for s in sorties.get(base, ())]
        for day in days:
            mine = schedule[(schedule["base"] == base) & (schedule["day"] == day.day)]
            mine = mine.sort_values("takeoff_h")
            surge = (
                surge_multiple(durations, drones[base], day.windows, turnaround_min)
                if durations and drones[base] > 0
                else 0
            )
            rows.append(
                {
                    "base": base,
                    "day": day.day,
                    "date": day.date,
                    "delivery_drone": drone_types.get(base, ""),
                    "drones": int(drones[base]),
                    "shared": bool(shared.get(base, False)),
                    "sorties": len(mine),
                    "drone_hours": float((mine["landing_h"] - mine["takeoff_h"]).sum()),
                    "first_takeoff_local": mine["takeoff_local"].iloc[0] if len(mine) else "",
                    "latest_landing_local": mine.sort_values("landing_h")["landing_local"].iloc[-1]
                    if len(mine)
                    else "",
                    "worst_margin_km": float(mine["margin_km"].min()) if len(mine) else np.nan,
                    "surge_multiple": int(surge),
                    "supporting_days": float(supporting_days.get(base, np.nan)),
                    "stock_out_date": stock_out_date(start, supporting_days.get(base, np.nan)),
                    "shortfalls": shortfall_text(shortfalls.get(base, ())),
                }
            )
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
