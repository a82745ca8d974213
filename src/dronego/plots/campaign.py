"""The campaign's coverage curve (docs/model.md section 10): filmed share of the road
importance within reach against hours since campaign.start (local clock times on top, the
hours outside the flying windows shaded), every source on one plot, all bases and per base."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import matplotlib.pyplot as plt
import pandas as pd

from dronego.campaign.daylight import Clock
from dronego.plots.common import save_figure

#: Line style of each campaign source.
SOURCE_STYLES = {"planner": ("#1d4ed8", "-"), "walk": ("#111111", "--")}

#: Shade of the hours outside every flying window (the nights).
NIGHT = "#1e293b"


def night_spans(windows: pd.DataFrame, end: float) -> list[tuple[float, float]]:
    """The spans of [0, ``end``] hours outside every flying window (columns start_h, end_h,
    results/campaign/{source}/windows.csv)."""
    spans, t = [], 0.0
    for begin, stop in sorted(zip(windows["start_h"], windows["end_h"], strict=True)):
        if begin > t:
            spans.append((t, min(float(begin), end)))
        t = max(t, float(stop))
    if t < end:
        spans.append((t, end))
    return [(a, b) for a, b in spans if b > a]


def clock_ticks(clock: Clock, end: float, every_h: int = 6) -> tuple[list[float], list[str]]:
    """Hours since the start at every ``every_h`` local hours (00:00, 06:00, ...) within
    [0, ``end``], with labels: the day at local midnight, the time otherwise."""
    first = clock.at(0)
    step = 3600.0 * every_h
    midnight = first.replace(hour=0, minute=0, second=0, microsecond=0)
    k = math.ceil((first - midnight).total_seconds() / step - 1e-9)
    ticks, labels = [], []
    while True:
        hours = clock.hours(midnight) + k * every_h
        if hours > end + 1e-9:
            break
        moment = clock.at(hours)
        ticks.append(hours)
        labels.append(moment.strftime("%d %b") if moment.hour == 0 else moment.strftime("%H:%M"))
        k += 1
    return ticks, labels


def plot_coverage_curve(
    curves: pd.DataFrame,
    path: str | os.PathLike[str],
    targets: Sequence[float] = (0.5, 0.8, 0.95),
    hours: float | None = None,
    title: str = "Reconnaissance campaign",
    dpi: int = 130,
    windows: pd.DataFrame | None = None,
    clock: Clock | None = None,
) -> None:
    """One panel per scope of the curves (``all``, then ``base <b>``; results/campaign/
    {source}/curve.csv with ``source``): each source's filmed share (%) against hours since
    the start up to ``hours`` (default: the last landing), a step at every landing, the
    ``targets`` as dotted lines; the hours outside the flying ``windows`` (windows.csv)
    shaded, and the local clock times of ``clock`` on a top axis."""
    scopes = [s for s in curves["scope"].unique() if s != "island"]
    scopes = sorted(scopes, key=lambda s: (s != "all", s))
    fig, axes = plt.subplots(
        1, len(scopes), figsize=(4.2 * len(scopes), 4.0), dpi=dpi, squeeze=False, sharey=True
    )
    end = float(hours) if hours is not None else float(curves["hours"].max(), default=1.0)
    nights = night_spans(windows, max(end, 1.0)) if windows is not None else []
    for ax, scope in zip(axes[0], scopes, strict=True):
        for i, (begin, stop) in enumerate(nights):
            ax.axvspan(
                begin,
                stop,
                color=NIGHT,
                alpha=0.12,
                lw=0,
                label="no flying window" if i == 0 else None,
            )
        for source, curve in curves[curves["scope"] == scope].groupby("source", sort=False):
            colour, dash = SOURCE_STYLES.get(source, ("#7c3aed", ":"))
            curve = curve.sort_values("hours", kind="stable")
            # held flat from the last landing to the horizon
            x = [*curve["hours"], max(end, float(curve["hours"].iloc[-1]))]
            y = [*(100 * curve["share"]), 100 * float(curve["share"].iloc[-1])]
            ax.step(
                x,
                y,
                where="post",
                color=colour,
                ls=dash,
                lw=1.8,
                label=f"{source}: {100 * curve['share'].max():.1f} %",
            )
        for target in targets:
            ax.axhline(100 * target, color="#9ca3af", ls=":", lw=0.9)
        total = curves.loc[curves["scope"] == scope, "total"].iloc[0]
        label = "all bases" if scope == "all" else scope
        ax.set_title(f"{label} (road importance {total:,.0f})", fontsize=10)
        ax.set_xlabel("hours from campaign.start")
        ax.set_xlim(0, max(end, 1.0))
        if clock is not None:
            top = ax.secondary_xaxis("top")
            ticks, labels = clock_ticks(clock, max(end, 1.0), 6 if end <= 48 else 12)
            top.set_xticks(ticks, labels, fontsize=7)
            top.set_xlabel(f"local time ({clock.start.tzinfo})", fontsize=8)
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    axes[0][0].set_ylabel("filmed share of the road importance within reach (%)")
    fig.suptitle(
        f"{title}: share of the road importance within reach filmed, counted at landing "
        f"(dotted: {', '.join(f'{100 * t:g} %' for t in targets)})",
        fontsize=11,
    )
    save_figure(fig, path)
