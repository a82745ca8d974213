"""Figure of the experience-learning comparison (docs/model.md section 7)."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from dronego.plots.common import save_figure

#: Line colour of each second-batch condition.
CONDITION_COLOURS = {"without": "#555555", "with": "#d62728", "control": "#1f77b4"}
CONDITION_LABELS = {
    "without": "without learning (uniform proposals)",
    "with": "with the network (best routes)",
    "control": "control network (random feasible routes)",
}


def plot_learning(
    comparison: pd.DataFrame,
    history: pd.DataFrame,
    walks: pd.DataFrame,
    path: str | os.PathLike[str],
    title: str = "",
) -> None:
    """One column per base: the networks' validation loss per epoch beside the uniform
    proposal's, and, for each condition of the second batch, the share of its walkers that
    got home with a route covering at least x (legend: feasible share and mean coverage of
    the feasible routes)."""
    bases = sorted(comparison["base"].unique())
    fig, axes = plt.subplots(2, len(bases), figsize=(4.6 * len(bases), 7.5), squeeze=False)
    for i, base in enumerate(bases):
        top, bottom = axes[0, i], axes[1, i]
        mine = history[history["base"] == base]
        uniform = {}
        for network, colour in (
            ("learned", CONDITION_COLOURS["with"]),
            ("control", CONDITION_COLOURS["control"]),
        ):
            curve = mine[mine["network"] == network]
            top.plot(curve["epoch"], curve["validation_loss"], color=colour, label=network)
            uniform[network] = (curve["uniform_validation_loss"].iloc[0], colour)
        (a, colour_a), (b, colour_b) = uniform["learned"], uniform["control"]
        if abs(a - b) < 5e-3:  # (nearly) the same: one line
            top.axhline(a, color=CONDITION_COLOURS["without"], ls=":", label="uniform proposal")
        else:
            top.axhline(a, color=colour_a, ls=":", label="uniform (learned's validation)")
            top.axhline(b, color=colour_b, ls=":", label="uniform (control's validation)")
        top.set_title(f"base {base}: validation loss")
        top.set_xlabel("epoch")
        top.set_ylabel("cross-entropy (nats per move)")
        top.legend(fontsize=8)
        batch = walks[walks["base"] == base]
        for condition, colour in CONDITION_COLOURS.items():
            walkers = batch[batch["learning"] == condition]
            home = walkers["outcome"].astype(str) == "home"
            values = np.sort(walkers.loc[home, "coverage"].to_numpy())
            if len(values) == 0:
                continue
            # Share of all walkers that got home with coverage >= x (at x = 0: feasible share).
            share = (len(values) - np.arange(len(values))) / len(walkers)
            row = comparison[(comparison["base"] == base) & (comparison["learning"] == condition)]
            label = (
                f"{condition}: feasible {row['feasible_share'].iloc[0]:.2f}, "
                f"mean {row['mean_coverage_feasible'].iloc[0]:.1f}"
            )
            bottom.step(values, share, where="post", color=colour, label=label)
        bottom.set_yscale("log")
        bottom.set_title(f"base {base}: second batch, feasible routes")
        bottom.set_xlabel("coverage (importance units)")
        bottom.set_ylabel("share of walkers home with coverage >= x")
        bottom.legend(fontsize=8)
    fig.suptitle(f"{title}\nexperience learning: the same walkers with and without".lstrip())
    fig.tight_layout()
    save_figure(fig, path)
