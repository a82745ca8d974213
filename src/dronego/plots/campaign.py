"""The campaign's coverage curve (docs/model.md section 10): filmed share of the road
importance within reach against hours, every source on one plot, all bases and per base."""

from __future__ import annotations

import os
from collections.abc import Sequence

import matplotlib.pyplot as plt
import pandas as pd

from dronego.plots.common import save_figure

#: Line style of each campaign source.
SOURCE_STYLES = {"planner": ("#1d4ed8", "-"), "walk": ("#111111", "--")}


def plot_coverage_curve(
    curves: pd.DataFrame,
    path: str | os.PathLike[str],
    targets: Sequence[float] = (0.5, 0.8, 0.95),
    hours: float | None = None,
    title: str = "Reconnaissance campaign",
    dpi: int = 130,
) -> None:
    """One panel per scope of the curves (``all``, then ``base <b>``; results/campaign/
    {source}/curve.csv with ``source``): each source's filmed share (%) against hours up to
    ``hours`` (default: the last landing), a step at every landing, the ``targets`` as dotted
    lines."""
    scopes = [s for s in curves["scope"].unique() if s != "island"]
    scopes = sorted(scopes, key=lambda s: (s != "all", s))
    fig, axes = plt.subplots(
        1, len(scopes), figsize=(4.2 * len(scopes), 4.0), dpi=dpi, squeeze=False, sharey=True
    )
    end = float(hours) if hours is not None else float(curves["hours"].max(), default=1.0)
    for ax, scope in zip(axes[0], scopes, strict=True):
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
        ax.set_xlabel("hours from the first take-off")
        ax.set_xlim(0, max(end, 1.0))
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
