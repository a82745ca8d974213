"""The memo's inputs and the text of their cells (docs/model.md section 14): the result tables
(:class:`MemoTables`) and run settings (:class:`MemoParams`) it reads, the columns it needs,
look-ups by base and scope, and numbers, shares, hours and times as the memo writes them.
Pure: no file is read here."""

from __future__ import annotations

import datetime as dt
import math
from collections.abc import Sequence
from dataclasses import dataclass

import pandas as pd

from dronego.errors import InputDataError


@dataclass(frozen=True)
class MemoTables:
    """The result tables the memo reads: results/tradeoffs/container_mix.csv,
    recommendation.csv and bases_k.csv, results/bases/bases.csv and base_destinations.csv
    (``assignment``), results/containers/containers.csv, results/fleet/fleet.csv,
    results/delivery/summary.csv and schedule.csv, results/campaign/summary.csv, and the labels
    of the no-fly polygons in force (``no_fly``, one per polygon; empty: none)."""

    container_mix: pd.DataFrame
    recommendation: pd.DataFrame
    bases_k: pd.DataFrame
    bases: pd.DataFrame
    assignment: pd.DataFrame
    containers: pd.DataFrame
    fleet: pd.DataFrame
    delivery_summary: pd.DataFrame
    delivery_schedule: pd.DataFrame
    campaign_summary: pd.DataFrame
    no_fly: tuple[str, ...] = ()


@dataclass(frozen=True)
class MemoParams:
    """The run's settings the memo states: its ``name``, the container fill shipped
    (``fill``: ``paper`` or ``recommended``, config fleet.fill), the campaign's ``targets``
    (shares, e.g. 0.8), horizon ``hours`` (h), ``start`` (local ISO date and time, or None) and
    ``timezone`` (IANA name or ``auto``), fleet.tight_margin_km (km), the stock floor
    tradeoff.min_supporting_days (days) and the campaign ``source`` whose summary rows it
    reads."""

    name: str
    fill: str
    targets: tuple[float, ...]
    hours: float
    start: str | None
    timezone: str
    tight_margin_km: float
    min_supporting_days: float
    source: str = "planner"


#: The columns each table must have (the memo's inputs), by its field of :class:`MemoTables`.
REQUIRED = {
    "container_mix": ("base", "mix", "paper", "recommended", "flying_reconnaissance",
                      "shipped_drones", "supporting_days", "keeps_floor", "surge_multiple"),
    "recommendation": ("base", "mix", "flying_reconnaissance", "supporting_days",
                       "surge_multiple", "target", "hours_to_target",
                       "paper_flying_reconnaissance", "paper_supporting_days",
                       "paper_surge_multiple", "paper_hours_to_target", "reason"),
    "bases_k": ("k", "chosen", "n_unreachable", "unreachable", "share", "island_share"),
    "bases": ("base", "lat", "lon", "delivery_drone"),
    "assignment": ("destination", "base", "distance_km", "tight", "status"),
    "containers": ("base", "fill_ratio", "supporting_days"),
    "fleet": ("base", "drone", "role", "count"),
    "delivery_summary": ("base", "day", "date", "delivery_drone", "drones", "shared", "sorties",
                         "drone_hours", "first_takeoff_local", "latest_landing_local",
                         "surge_multiple", "supporting_days", "stock_out_date", "shortfalls"),
    "delivery_schedule": ("base", "destination", "margin_km"),
    "campaign_summary": ("source", "scope", "share", "sorties", "flown_km"),
}  # fmt: skip


def check_tables(tables: MemoTables) -> None:
    """Raise :class:`InputDataError` naming the table and columns when a table lacks a column
    the memo reads."""
    for field, columns in REQUIRED.items():
        missing = [c for c in columns if c not in getattr(tables, field).columns]
        if missing:
            raise InputDataError(f"memo: the {field} table lacks the columns {missing}")


# --- cells as text ----------------------------------------------------------------------


def missing(value: object) -> bool:
    """Whether ``value`` is empty: None, NaN or a blank string."""
    if value is None:
        return True
    if isinstance(value, str):
        return not value.strip()
    return isinstance(value, float) and math.isnan(value)


def hours_text(hours: object, horizon_h: float, unit: bool = True) -> str:
    """``hours`` (h) as ``6.66 h`` (``6.66`` without ``unit``); NaN as ``not within 72 h``."""
    if missing(hours):
        return f"not within {horizon_h:g} h"
    return f"{float(hours):.2f}" + (" h" if unit else "")


def days_text(days: object) -> str:
    """Supporting ``days`` as a whole number (they are floored) or ``-`` when missing."""
    return "-" if missing(days) else f"{float(days):.0f}"


def multiple_text(multiple: object) -> str:
    """A surge multiple as ``12x``; missing as ``none``."""
    return "none" if missing(multiple) else f"{float(multiple):.0f}x"


def share_text(share: object) -> str:
    """A share (0-1) as a percentage, ``41.2 %``."""
    return "-" if missing(share) else f"{100 * float(share):.1f} %"


def clock_text(iso: object, with_day: bool = True) -> str:
    """A local ISO time ``2017-09-22T12:03:44-04:00`` as ``Fri 22 Sep 12:03`` (``12:03``
    without ``with_day``); missing as ``-``."""
    if missing(iso):
        return "-"
    moment = dt.datetime.fromisoformat(str(iso))
    return moment.strftime("%a %d %b %H:%M" if with_day else "%H:%M")


def target_label(target: float) -> str:
    """A target share as ``80 %``."""
    return f"{100 * float(target):g} %"


def md_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A markdown pipe table of ``header`` and ``rows`` (cells as text)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def pairs(text: object) -> list[tuple[str, float]]:
    """``PRCH:1.23;HPS:0.40`` as [("PRCH", 1.23), ("HPS", 0.40)]; empty or NaN as []."""
    if missing(text):
        return []
    return [(k, float(v)) for k, v in (item.split(":") for item in str(text).split(";"))]


def counts(text: object) -> str:
    """``B:8;H:2`` (drones shipped by type) as ``8 B, 2 H``."""
    return ", ".join(f"{n:.0f} {k}" for k, n in pairs(text)) or "none"


# --- look-ups ---------------------------------------------------------------------------


def base_ids(tables: MemoTables) -> list[int]:
    """The bases of the run (results/bases/bases.csv), ascending."""
    return sorted(int(b) for b in tables.bases["base"])


def row_of(frame: pd.DataFrame, base: int) -> pd.Series:
    """The row of ``base`` in a one-row-per-base table; InputDataError when it has none."""
    rows = frame[frame["base"].astype(int) == int(base)]
    if rows.empty:
        raise InputDataError(f"memo: no row for base {base} in a per-base table")
    return rows.iloc[0]


def local_zone(params: MemoParams, tables: MemoTables) -> str:
    """The local time the memo's clock times are in: the configured zone, or with ``auto`` the
    UTC offset of the delivery plan's first take-off (``UTC-04:00``)."""
    if params.timezone and params.timezone != "auto":
        return str(params.timezone)
    stamps = tables.delivery_summary["first_takeoff_local"].dropna()
    if stamps.empty:
        return "local time"
    offset = dt.datetime.fromisoformat(str(stamps.iloc[0])).strftime("%z")
    return f"UTC{offset[:3]}:{offset[3:]}" if offset else "local time"


def campaign_rows(tables: MemoTables, params: MemoParams) -> pd.DataFrame:
    """The campaign summary rows of ``params.source``; InputDataError when there are none."""
    rows = tables.campaign_summary[tables.campaign_summary["source"] == params.source]
    if rows.empty or "all" not in set(rows["scope"]):
        raise InputDataError(f"memo: the campaign summary has no row of source {params.source!r}")
    return rows


def scope_row(tables: MemoTables, params: MemoParams, scope: str) -> pd.Series | None:
    """The campaign summary row of ``scope`` (``all``, ``base 1``, ``island``), or None."""
    rows = campaign_rows(tables, params)
    rows = rows[rows["scope"] == scope]
    return rows.iloc[0] if len(rows) else None


def target(tables: MemoTables, params: MemoParams) -> float:
    """The share the recommendation films soonest (recommendation.csv ``target``; the middle
    campaign target when the table is empty)."""
    if len(tables.recommendation):
        return float(tables.recommendation["target"].iloc[0])
    return float(params.targets[len(params.targets) // 2])


def mix_column(share: float) -> str:
    """The column of container_mix.csv of the hours to ``share`` (``hours_to_80``)."""
    return f"hours_to_{round(100 * share)}"


def changed_bases(tables: MemoTables) -> list[int]:
    """The bases whose recommended mix is not the paper's fill (mix 0)."""
    rec = tables.recommendation
    return sorted(int(b) for b in rec.loc[rec["mix"].astype(int) != 0, "base"])
