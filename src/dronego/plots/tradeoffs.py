"""The trade-offs' figures (docs/model.md section 14). Per base, the campaign's hours to
``tradeoff.target`` of the base's reach against the days of medical stock its container keeps,
one point per container mix of the sweep (results/tradeoffs/container_mix.csv), the paper's fill
and the recommended mix marked, the stock floor drawn; and per number of bases k
(results/tradeoffs/bases_k.csv) the hours to each target share within reach of the k bases, the
share filmed at the horizon (within reach and of the whole island) and the destinations the k
bases leave out of reach."""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter

from dronego.errors import InputDataError
from dronego.plots.common import save_figure

#: Columns the container-mix figure reads (besides the hours to the target, :func:`hours_column`).
MIX_COLUMNS = (
    "base",
    "mix",
    "paper",
    "recommended",
    "reconnaissance_drone",
    "flying_reconnaissance",
    "supporting_days",
)
#: Columns of the plotted points (:func:`mix_points`).
POINT_COLUMNS = ("mix", "supporting_days", "hours", "reached", "label", "paper", "recommended")
#: Columns the bases-k figure reads (besides the hours to each target, :func:`hours_column`).
K_COLUMNS = ("k", "chosen", "unreachable", "shortfalls", "share", "island_share", "hours")
#: Columns of the plotted bars of the hours (:func:`k_bars`).
BAR_COLUMNS = ("k", "target", "hours", "reached")

#: Colours: every mix, the paper's fill, the recommended mix, the stock floor.
MIX_COLOUR = "#1d4ed8"
PAPER_COLOUR = "#b45309"
RECOMMENDED_COLOUR = "#15803d"
FLOOR_COLOUR = "#b91c1c"
#: Colours of the target shares' bars (bases-k figure), in the order of the targets.
TARGET_COLOURS = ("#93c5fd", "#3b82f6", "#1e3a8a", "#0f172a")
#: Ratio of the largest to the smallest supporting days beyond which the x axis is logarithmic.
LOG_SPAN = 20.0


def _require(table: pd.DataFrame, columns: Iterable[str], what: str) -> None:
    """An InputDataError naming ``what`` and the ``columns`` it lacks."""
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise InputDataError(f"{what} has no column(s) {', '.join(missing)}")


def hours_column(target: float) -> str:
    """The column of the hours to a target share (a fraction, e.g. 0.8 -> ``hours_to_80``)."""
    return f"hours_to_{round(100 * float(target))}"


def percent(target: float) -> str:
    """A target share as text: 0.8 -> ``80 %``."""
    return f"{round(100 * float(target))} %"


def flags(values: pd.Series) -> np.ndarray:
    """Booleans of a column read from CSV (``True``/``False``, 1/0 or their text)."""
    return np.array(
        [str(v).strip().lower() in ("true", "1", "1.0", "yes") for v in values], dtype=bool
    )


def mix_points(table: pd.DataFrame, base: int, target: float, hours: float) -> pd.DataFrame:
    """The points of ``base``'s container-mix figure (:data:`POINT_COLUMNS`), one per mix of
    results/tradeoffs/container_mix.csv in mix order: ``supporting_days`` (x, days), ``hours``
    (y: hours from campaign.start to ``target`` of the base's reach; ``hours``, the horizon in
    h, where the mix does not reach it within the horizon), ``reached`` (False there),
    ``label`` (its flying reconnaissance drones, ``4 B``), ``paper`` and ``recommended``."""
    column = hours_column(target)
    _require(table, (*MIX_COLUMNS, column), "the container mix table")
    own = table[table["base"].astype(int) == int(base)].sort_values("mix", kind="stable")
    if own.empty:
        raise InputDataError(f"the container mix table has no row of base {int(base)}")
    to_target = own[column].astype(float).to_numpy()
    reached = np.isfinite(to_target)
    return pd.DataFrame(
        {
            "mix": own["mix"].astype(int).to_numpy(),
            "supporting_days": own["supporting_days"].astype(float).to_numpy(),
            "hours": np.where(reached, to_target, float(hours)),
            "reached": reached,
            "label": [
                f"{int(n)} {d}"
                for n, d in zip(
                    own["flying_reconnaissance"], own["reconnaissance_drone"], strict=True
                )
            ],
            "paper": flags(own["paper"]),
            "recommended": flags(own["recommended"]),
        }
    )


def days_axis(ax, days: Sequence[float]) -> bool:
    """Zoom ``ax``'s x axis to ``days`` (supporting days, with the stock floor): logarithmic
    when the largest is more than :data:`LOG_SPAN` times the smallest (all positive), else
    linear with a margin. Returns whether it is logarithmic."""
    values = [float(v) for v in days if math.isfinite(float(v))] or [0.0, 1.0]
    low, high = min(values), max(values)
    if low > 0 and high / low > LOG_SPAN:
        ax.set_xscale("log")
        ax.set_xlim(low / 1.35, high * 1.35)
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:,.0f}".replace(",", " ")))
        return True
    pad = 0.08 * (high - low) if high > low else max(1.0, 0.1 * abs(high))
    ax.set_xlim(low - pad, high + pad)
    return False


def container_mix_figure(
    table: pd.DataFrame,
    base: int,
    target: float,
    floor_days: float,
    hours: float,
    dpi: int = 120,
):
    """The container-mix figure of ``base`` (results/tradeoffs/container_mix.csv): x the days
    of stock its container keeps (supporting days; log scale when they span more than
    :data:`LOG_SPAN` times), y the hours from campaign.start to ``target`` of the base's reach
    (h), one point per mix (:func:`mix_points`) labelled with its flying reconnaissance
    drones, the paper's fill (square) and the recommended mix (star) marked, mixes that do not
    reach the target within the horizon ``hours`` (h) drawn at it as open triangles, the stock
    floor ``floor_days`` (days, tradeoff.min_supporting_days) as a vertical dashed line.
    Returns the matplotlib figure; its artists carry gids (``reached``, ``not_reached``,
    ``paper``, ``recommended``, ``floor``, ``sweep``), each point's label is a text of gid
    ``label`` and the floor's ``floor_label``."""
    points = mix_points(table, base, target, hours)
    points = points[np.isfinite(points["supporting_days"])]
    fig, ax = plt.subplots(figsize=(8.4, 5.4), dpi=dpi)
    reached, missed = points[points["reached"]], points[~points["reached"]]
    if len(reached) > 1:
        ax.plot(
            reached["supporting_days"],
            reached["hours"],
            color=MIX_COLOUR,
            ls=":",
            lw=1.0,
            alpha=0.6,
            gid="sweep",
        )
    if len(reached):
        ax.scatter(
            reached["supporting_days"],
            reached["hours"],
            s=46,
            color=MIX_COLOUR,
            zorder=3,
            label="mix of the sweep",
            gid="reached",
        )
    if len(missed):
        ax.axhline(float(hours), color="#6b7280", ls=":", lw=0.9)
        ax.scatter(
            missed["supporting_days"],
            missed["hours"],
            marker="^",
            s=80,
            facecolors="none",
            edgecolors=MIX_COLOUR,
            lw=1.4,
            zorder=3,
            label=f"not within {float(hours):g} h (drawn at the horizon)",
            gid="not_reached",
        )
    paper = points[points["paper"]]
    ax.scatter(
        paper["supporting_days"],
        paper["hours"],
        marker="s",
        s=190,
        facecolors="none",
        edgecolors=PAPER_COLOUR,
        lw=2.0,
        zorder=4,
        label="the paper's fill",
        gid="paper",
    )
    chosen = points[points["recommended"]]
    ax.scatter(
        chosen["supporting_days"],
        chosen["hours"],
        marker="*",
        s=300,
        color=RECOMMENDED_COLOUR,
        edgecolors="k",
        lw=0.6,
        zorder=5,
        label="the recommended mix",
        gid="recommended",
    )
    ax.axvline(
        float(floor_days),
        color=FLOOR_COLOUR,
        ls="--",
        lw=1.3,
        label=f"stock floor {float(floor_days):g} days",
        gid="floor",
    )
    ax.annotate(
        f"stock floor {float(floor_days):g} days",
        (float(floor_days), 1.0),
        xycoords=("data", "axes fraction"),
        xytext=(-4, -6),
        textcoords="offset points",
        rotation=90,
        ha="right",
        va="top",
        fontsize=8,
        color=FLOOR_COLOUR,
        gid="floor_label",
    )
    for p in points.itertuples():
        ax.annotate(
            p.label,
            (p.supporting_days, p.hours),
            xytext=(8, -14 if not p.reached else 7),
            textcoords="offset points",
            fontsize=9,
            weight="bold" if p.recommended else "normal",
            gid="label",
        )
    log = days_axis(ax, [*points["supporting_days"], float(floor_days)])
    top = float(hours) if len(missed) or not len(reached) else float(reached["hours"].max())
    ax.set_ylim(0.0, 1.12 * top if top > 0 else 1.0)
    scale = ", log scale" if log else ""
    ax.set_xlabel(f"days of medical stock the container keeps (supporting days{scale})")
    ax.set_ylabel(f"hours from campaign.start to {percent(target)} of the base's reach (h)")
    ax.set_title(
        f"Base {int(base)}: hours to {percent(target)} of its reach against days of stock",
        fontsize=11,
    )
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="best")
    return fig


def plot_container_mix(
    table: pd.DataFrame,
    base: int,
    target: float,
    floor_days: float,
    hours: float,
    path: str | os.PathLike[str],
) -> None:
    """Write ``base``'s :func:`container_mix_figure` to ``path`` (PNG)."""
    save_figure(container_mix_figure(table, base, target, floor_days, hours), path)


def container_mix_figures(
    table: pd.DataFrame,
    target: float,
    floor_days: float,
    hours: float,
    folder: str | os.PathLike[str],
) -> list[Path]:
    """Write ``folder``/base_<n>.png (the folder created) for every base of
    results/tradeoffs/container_mix.csv: its :func:`container_mix_figure` at ``target`` (a
    fraction), the stock floor ``floor_days`` (days) and the horizon ``hours`` (h). Returns the
    paths written, in base order."""
    _require(table, MIX_COLUMNS, "the container mix table")
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for base in sorted({int(b) for b in table["base"]}):
        path = out / f"base_{base}.png"
        plot_container_mix(table, base, target, floor_days, hours, path)
        written.append(path)
    return written


def k_bars(table: pd.DataFrame, targets: Sequence[float]) -> pd.DataFrame:
    """The bars of the hours of the bases-k figure (:data:`BAR_COLUMNS`), one per (k, target)
    in k order, then the targets' order: ``hours`` from campaign.start to ``target`` of the
    road importance within reach of the k bases (h; NaN where not reached within the horizon)
    and ``reached``."""
    columns = [hours_column(t) for t in targets]
    _require(table, ("k", *columns), "the bases-k table")
    rows = []
    for r in table.sort_values("k", kind="stable").to_dict("records"):
        for t, column in zip(targets, columns, strict=True):
            value = float(r[column])
            rows.append(
                {
                    "k": int(r["k"]),
                    "target": float(t),
                    "hours": value,
                    "reached": math.isfinite(value),
                }
            )
    return pd.DataFrame(rows, columns=list(BAR_COLUMNS))


def shortfall_km(shortfalls: object) -> dict[str, float]:
    """``CMC:33.37;HIMA:2.04`` (bases_k.csv ``shortfalls``) as {destination: km short}."""
    if not isinstance(shortfalls, str) or not shortfalls.strip():
        return {}
    pairs = (item.split(":") for item in shortfalls.split(";") if item.strip())
    return {d.strip(): float(km) for d, km in pairs}


def unreachable_note(unreachable: object, shortfalls: object) -> str:
    """The note under a k: ``reaches every destination``, or ``out of reach:`` and one line
    per destination of ``unreachable`` (``CMC;HIMA``) with its km short from ``shortfalls``
    (:func:`shortfall_km`) where known."""
    names = [d.strip() for d in str(unreachable).split(";")] if isinstance(unreachable, str) else []
    names = [d for d in names if d]
    if not names:
        return "reaches every destination"
    km = shortfall_km(shortfalls)
    lines = [f"{d} {km[d]:.2f} km short" if d in km else d for d in names]
    return "out of reach:\n" + "\n".join(lines)


def bases_k_figure(table: pd.DataFrame, targets: Sequence[float], dpi: int = 120):
    """The bases-k figure of results/tradeoffs/bases_k.csv: left, per k the hours from
    campaign.start to each of ``targets`` (fractions) of the road importance within reach of
    the k bases (grouped bars, h; a target not reached within the horizon an empty hatched bar
    up to it, marked "not reached"), the destinations the k bases leave out of reach (with
    the km short) under each k; right, the share filmed at the horizon (%), within reach of
    the k bases and of the whole island. The chosen k is shaded and its tick says so. Returns
    the matplotlib figure; the hour bars carry the gid ``hours <t>``, the unreached ones
    ``not reached <t>``, the shares ``share`` and ``island_share``, the notes ``note <k>``."""
    _require(table, (*K_COLUMNS, *(hours_column(t) for t in targets)), "the bases-k table")
    rows = table.sort_values("k", kind="stable").reset_index(drop=True)
    ks = [int(k) for k in rows["k"]]
    where = {k: i for i, k in enumerate(ks)}
    chosen = [int(k) for k, c in zip(rows["k"], flags(rows["chosen"]), strict=True) if c]
    horizon = float(rows["hours"].max()) if len(rows) else 24.0
    bars = k_bars(rows, targets)
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(12.0, 5.8), dpi=dpi, gridspec_kw={"width_ratios": [2.2, 1.0]}
    )
    width = 0.8 / max(len(targets), 1)
    for j, t in enumerate(targets):
        offset = (j - (len(targets) - 1) / 2) * width
        mine = bars[bars["target"] == float(t)]
        x = np.array([where[k] + offset for k in mine["k"]], dtype=float)
        colour = TARGET_COLOURS[j % len(TARGET_COLOURS)]
        ok = mine["reached"].to_numpy(dtype=bool)
        drawn = left.bar(
            x[ok],
            mine["hours"][ok],
            width * 0.92,
            color=colour,
            edgecolor="k",
            lw=0.5,
            label=f"{percent(t)} of the reach",
            gid=f"hours {t:g}",
        )
        left.bar_label(drawn, fmt="%.1f", fontsize=7, padding=2)
        if (~ok).any():
            left.bar(
                x[~ok],
                [horizon] * int((~ok).sum()),
                width * 0.92,
                facecolor="none",
                edgecolor=colour,
                hatch="//",
                lw=0.8,
                gid=f"not reached {t:g}",
            )
            for xi in x[~ok]:
                left.text(xi, 0.03 * horizon, "not reached", rotation=90, ha="center", fontsize=7)
    handles, _ = left.get_legend_handles_labels()
    if (~bars["reached"]).any():
        handles.append(
            Patch(
                facecolor="none",
                edgecolor="#374151",
                hatch="//",
                label=f"not reached within {horizon:g} h (drawn to the horizon)",
            )
        )
    for ax in (left, right):
        for k in chosen:
            ax.axvspan(
                where[k] - 0.46, where[k] + 0.46, color="#fde68a", alpha=0.45, lw=0, zorder=0
            )
        ax.set_xticks(
            range(len(ks)), [f"k = {k}" + ("\n(chosen)" if k in chosen else "") for k in ks]
        )
        ax.set_xlim(-0.6, len(ks) - 0.4)
        ax.grid(axis="y", alpha=0.3)
    for i, r in rows.iterrows():
        left.text(
            i,
            -0.16,
            unreachable_note(r["unreachable"], r["shortfalls"]),
            transform=left.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=8,
            color=FLOOR_COLOUR if isinstance(r["unreachable"], str) and r["unreachable"] else "k",
            gid=f"note {int(r['k'])}",
        )
    left.set_ylim(0.0, 1.12 * horizon)
    left.set_ylabel("hours from campaign.start (h)")
    left.set_title("Hours to each share of the road importance within reach of the k bases")
    left.legend(handles=handles, fontsize=8, loc="upper right")
    x = np.arange(len(ks), dtype=float)
    shares = (
        ("share", -0.2, "#60a5fa", "within reach of the k bases"),
        ("island_share", 0.2, "#f59e0b", "of the whole island"),
    )
    for column, offset, colour, label in shares:
        drawn = right.bar(
            x + offset,
            100 * rows[column].astype(float),
            0.38,
            color=colour,
            edgecolor="k",
            lw=0.5,
            label=label,
            gid=column,
        )
        right.bar_label(drawn, fmt="%.1f", fontsize=7, padding=2)
    right.set_ylim(0.0, 108.0)
    right.set_ylabel(f"road importance filmed at the horizon ({horizon:g} h, %)")
    right.set_title("Share filmed at the horizon")
    right.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    fig.suptitle(
        "Number of bases k: hours to film the roads within reach, share filmed, "
        "destinations out of reach (shaded: the k the bases stage chose)",
        fontsize=11,
    )
    return fig


def plot_bases_k(
    table: pd.DataFrame,
    targets: Sequence[float],
    path: str | os.PathLike[str],
) -> None:
    """Write the :func:`bases_k_figure` of results/tradeoffs/bases_k.csv at ``targets``
    (fractions, campaign.targets) to ``path`` (PNG)."""
    save_figure(bases_k_figure(table, targets), path)
