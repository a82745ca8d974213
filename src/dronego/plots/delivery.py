"""The timeline of a base's drones (docs/model.md section 13): one horizontal lane per flying
drone, its delivery sorties (results/delivery/schedule.csv) and reconnaissance sorties
(results/campaign/{source}/schedule.csv) drawn in different colours and hatches, the hours
outside the flying windows (the nights) shaded, hours since campaign.start on the x axis with
local clock labels. A drone is known by its type and its number within the base, so a drone
that both delivers and films (its type is the base's delivery and reconnaissance type) has one
lane with both kinds of sortie."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.patches import Patch

from dronego.campaign.daylight import Clock
from dronego.errors import InputDataError
from dronego.plots.campaign import NIGHT, clock_ticks, night_spans
from dronego.plots.common import save_figure

#: Columns the timeline reads from the delivery schedule (results/delivery/schedule.csv).
DELIVERY_COLUMNS = (
    "base",
    "drone",
    "drone_type",
    "destination",
    "takeoff_h",
    "arrival_h",
    "departure_h",
    "landing_h",
)
#: Columns it reads from a campaign schedule (results/campaign/{source}/schedule.csv).
RECONNAISSANCE_COLUMNS = ("base", "drone", "drone_model", "takeoff_h", "landing_h")
#: Columns of the bar table (:func:`timeline_bars`).
BAR_COLUMNS = (
    "lane",
    "drone_type",
    "drone",
    "kind",
    "start_h",
    "end_h",
    "unload_start_h",
    "unload_end_h",
    "destination",
)

#: Face colour, hatch and edge colour of each kind of sortie (readable in black and white).
STYLES = {
    "delivery": {"facecolor": "#f59e0b", "hatch": "///", "edgecolor": "#7c2d12"},
    "reconnaissance": {"facecolor": "#93c5fd", "hatch": "...", "edgecolor": "#1e3a8a"},
}
#: Legend text of each kind of sortie.
LABELS = {
    "delivery": "delivery sortie (out loaded, back empty)",
    "reconnaissance": "reconnaissance sortie",
}
#: Colour of the unloading time at the destination, drawn inside a delivery bar.
UNLOAD_COLOUR = "#7c2d12"


def _require(table: pd.DataFrame, columns: Iterable[str], what: str) -> None:
    """An InputDataError naming ``what`` and the ``columns`` it lacks."""
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InputDataError(f"{what} has no column(s) {', '.join(missing)}")


def lane_name(drone_type: str, drone: int) -> str:
    """A lane's label: the drone's type and its number within the base (``B #1``)."""
    return f"{drone_type} #{int(drone)}"


def timeline_bars(
    deliveries: pd.DataFrame, reconnaissance: pd.DataFrame, base: int
) -> pd.DataFrame:
    """The bars of ``base``'s timeline (:data:`BAR_COLUMNS`), one per sortie: its lane
    (:func:`lane_name` of the drone's type and number within the base), ``kind`` (delivery or
    reconnaissance), ``start_h`` (take-off) and ``end_h`` (landing back at the base), for a
    delivery the unloading time at the destination (``unload_start_h``: arrival,
    ``unload_end_h``: take-off from it; NaN for reconnaissance) and its destination ('' for
    reconnaissance); all hours since campaign.start. ``deliveries``: the delivery schedule
    (:data:`DELIVERY_COLUMNS`); ``reconnaissance``: a campaign schedule
    (:data:`RECONNAISSANCE_COLUMNS`). Sorted by lane order (drones that deliver first, then
    by type and number), then take-off."""
    _require(deliveries, DELIVERY_COLUMNS, "the delivery schedule")
    _require(reconnaissance, RECONNAISSANCE_COLUMNS, "the campaign schedule")
    own = deliveries[deliveries["base"] == int(base)]
    films = reconnaissance[reconnaissance["base"] == int(base)]
    parts = [
        pd.DataFrame(
            {
                "drone_type": own["drone_type"].astype(str),
                "drone": own["drone"].astype(int),
                "kind": "delivery",
                "start_h": own["takeoff_h"].astype(float),
                "end_h": own["landing_h"].astype(float),
                "unload_start_h": own["arrival_h"].astype(float),
                "unload_end_h": own["departure_h"].astype(float),
                "destination": own["destination"].astype(str),
            }
        ),
        pd.DataFrame(
            {
                "drone_type": films["drone_model"].astype(str),
                "drone": films["drone"].astype(int),
                "kind": "reconnaissance",
                "start_h": films["takeoff_h"].astype(float),
                "end_h": films["landing_h"].astype(float),
                "unload_start_h": float("nan"),
                "unload_end_h": float("nan"),
                "destination": "",
            }
        ),
    ]
    parts = [p for p in parts if len(p)]
    if not parts:
        return pd.DataFrame(columns=list(BAR_COLUMNS))
    bars = pd.concat(parts, ignore_index=True)
    bars["lane"] = [lane_name(t, d) for t, d in zip(bars["drone_type"], bars["drone"], strict=True)]
    delivers = set(bars.loc[bars["kind"] == "delivery", "lane"])
    bars["_rank"] = [0 if lane in delivers else 1 for lane in bars["lane"]]
    bars = bars.sort_values(["_rank", "drone_type", "drone", "start_h"], kind="stable")
    return bars[list(BAR_COLUMNS)].reset_index(drop=True)


def timeline_title(base: int, delivery_type: str, bars: pd.DataFrame) -> str:
    """The figure's title: the base, its delivery drone type ``delivery_type``
    (results/bases/bases.csv) and the types of its reconnaissance sorties in ``bars``
    (:func:`timeline_bars`), saying when one type does both."""
    filming = sorted(set(bars.loc[bars["kind"] == "reconnaissance", "drone_type"]))
    if filming == [str(delivery_type)]:
        drones = f"drone {delivery_type} delivers and films (one timeline per drone)"
    elif filming:
        drones = f"delivery drone {delivery_type}, reconnaissance drone {', '.join(filming)}"
    else:
        drones = f"delivery drone {delivery_type}, no reconnaissance sortie"
    return f"Base {int(base)}: {drones}"


def timeline_figure(
    bars: pd.DataFrame,
    windows: pd.DataFrame,
    clock: Clock,
    hours: float,
    title: str,
    dpi: int = 110,
):
    """The timeline figure of one base's ``bars`` (:func:`timeline_bars`): one lane per
    drone (top to bottom in the bars' order), each sortie a bar from take-off to landing in
    its kind's :data:`STYLES`, a delivery's unloading at the destination a dark band inside
    its bar, the hours of [0, ``hours``] outside every flying window (``windows``: start_h,
    end_h, results/campaign/{source}/windows.csv) shaded, the x axis zoomed to [0, ``hours``]
    (the horizon) in hours since the start with the local clock times of ``clock`` as tick
    labels (hours on the top axis), a legend and ``title``. Returns the matplotlib figure."""
    _require(windows, ("start_h", "end_h"), "the windows table")
    end = max(float(hours), 1e-6)
    lanes = list(dict.fromkeys(bars["lane"]))
    fig, ax = plt.subplots(figsize=(14.0, 1.9 + 0.42 * max(len(lanes), 1)), dpi=dpi)
    for begin, stop in night_spans(windows, end):
        ax.axvspan(begin, stop, color=NIGHT, alpha=0.14, lw=0)
    row = {lane: i for i, lane in enumerate(lanes)}
    for kind, style in STYLES.items():
        mine = bars[bars["kind"] == kind]
        if len(mine):
            ax.barh(
                [row[lane] for lane in mine["lane"]],
                mine["end_h"] - mine["start_h"],
                left=mine["start_h"],
                height=0.62,
                linewidth=0.6,
                label=LABELS[kind],
                **style,
            )
    unload = bars[bars["kind"] == "delivery"]
    if len(unload):
        ax.barh(
            [row[lane] for lane in unload["lane"]],
            unload["unload_end_h"] - unload["unload_start_h"],
            left=unload["unload_start_h"],
            height=0.26,
            color=UNLOAD_COLOUR,
            linewidth=0,
            label="unloading at the destination",
        )
    ax.set_yticks(range(len(lanes)), lanes)
    ax.set_ylim(len(lanes) - 0.5 if lanes else 0.5, -0.5)
    ax.set_xlim(0.0, end)
    ticks, labels = clock_ticks(clock, end, 6 if end <= 48 else 12)
    ax.set_xticks(ticks, labels, fontsize=8)
    ax.set_xlabel(f"local time ({clock.start.tzinfo}); hours from campaign.start on the top axis")
    top = ax.secondary_xaxis("top")
    top.tick_params(labelsize=7)
    ax.grid(axis="x", alpha=0.3)
    if not lanes:
        ax.text(0.5, 0.5, "no sortie flies from this base", transform=ax.transAxes, ha="center")
    handles, _ = ax.get_legend_handles_labels()
    handles.append(Patch(color=NIGHT, alpha=0.14, lw=0, label="no flying window (night)"))
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(title, fontsize=11)
    return fig


def plot_timelines(
    deliveries: pd.DataFrame,
    reconnaissance: pd.DataFrame,
    windows: pd.DataFrame,
    bases: pd.DataFrame,
    folder: str | os.PathLike[str],
    clock: Clock,
    hours: float | None = None,
    dpi: int = 110,
) -> list[Path]:
    """Write ``folder``/base_<n>.png for every base of ``bases`` (results/bases/bases.csv:
    base, delivery_drone): the :func:`timeline_figure` of its delivery and reconnaissance
    sorties (:func:`timeline_bars`), zoomed to the horizon ``hours`` (campaign.hours; default
    the last window's end or landing). Returns the paths written, in base order."""
    _require(bases, ("base", "delivery_drone"), "the bases table")
    if hours is None:
        ends = [*windows["end_h"], *deliveries["landing_h"], *reconnaissance["landing_h"]]
        hours = max((float(v) for v in ends), default=24.0)
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for b in bases.sort_values("base").itertuples():
        bars = timeline_bars(deliveries, reconnaissance, int(b.base))
        title = timeline_title(int(b.base), str(b.delivery_drone), bars)
        fig = timeline_figure(bars, windows, clock, float(hours), title, dpi)
        path = out / f"base_{int(b.base)}.png"
        save_figure(fig, path)
        written.append(path)
    return written
