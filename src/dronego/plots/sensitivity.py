"""Figure of the sensitivity analyses (docs/model.md section 8): regressions, lognormal fits and
the neighbour rules, each on the population it names."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats

from dronego.analysis.sensitivity import FEASIBLE
from dronego.plots.common import save_figure
from dronego.walk.engine import lognormal_moments


def plot_sensitivity(
    feasible: pd.DataFrame,
    kept: pd.DataFrame,
    regression: pd.DataFrame,
    fits: pd.DataFrame,
    rules: pd.DataFrame,
    experiment: str | None,
    path: str | os.PathLike[str],
) -> None:
    """Top row: coverage of the feasible routes of ``experiment`` against alpha and beta
    with the OLS line (population feasible routes); bottom row: the alpha and beta of the
    ``kept`` routes (the best feasible routes) with their lognormal fit and the prior;
    right column: feasible share (of all walkers) and mean coverage of the feasible routes
    per experiment, with 95 % intervals. ``experiment`` None leaves the left panels empty
    (no experiment with varying parameters)."""
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), dpi=110)
    if experiment is not None:
        for col, parameter in enumerate(("alpha", "beta")):
            ax = axes[0, col]
            sample = feasible.sample(min(len(feasible), 5000), random_state=0)
            ax.scatter(sample[parameter], sample["coverage"], s=3, alpha=0.3)
            r = regression[
                (regression["experiment"] == experiment)
                & (regression["population"] == FEASIBLE)
                & (regression["parameter"] == parameter)
            ].iloc[0]
            xs = np.linspace(sample[parameter].min(), sample[parameter].max(), 50)
            ax.plot(
                xs,
                r["intercept"] + r["slope"] * xs,
                color="k",
                label=f"OLS slope {r['slope']:.2f}, R² {r['r2']:.3f}",
            )
            ax.set_xlabel(parameter)
            ax.set_ylabel("coverage (importance units)")
            ax.set_title(f"{experiment}, feasible routes: coverage on {parameter}")
            ax.legend(fontsize=8)
            ax = axes[1, col]
            values = kept[parameter].to_numpy()
            ax.hist(values, bins=30, density=True, alpha=0.5, label=f"kept routes ({len(kept)})")
            f = fits[
                (fits["experiment"] == experiment)
                & (fits["population"] == FEASIBLE)
                & (fits["parameter"] == parameter)
            ].iloc[0]
            xs = np.linspace(max(values.min(), 1e-6), values.max(), 200)
            ax.plot(
                xs,
                stats.lognorm(f["sigma"], 0, np.exp(f["mu"])).pdf(xs),
                label=f"fit: mean {f['fitted_mean']:.2f}, var {f['fitted_variance']:.2f}, "
                f"Lilliefors p {f['lilliefors_p']:.2g}",
            )
            mu, sigma = lognormal_moments(f["prior_mean"], f["prior_variance"])
            ax.plot(
                xs,
                stats.lognorm(sigma, 0, np.exp(mu)).pdf(xs),
                ls="--",
                label=f"prior: mean {f['prior_mean']:.2f}, var {f['prior_variance']:.2f}",
            )
            ax.set_xlabel(parameter)
            ax.set_title(
                f"{parameter} of the feasible routes with coverage >= {f['coverage_threshold']:.1f}"
            )
            ax.legend(fontsize=8)
    for row, (column, label) in enumerate(
        (
            ("feasible_share", "feasible share (of all walkers)"),
            ("mean_coverage_feasible", "mean coverage of the feasible routes"),
        )
    ):
        ax = axes[row, 2]
        ax.errorbar(
            rules["experiment"],
            rules[column],
            yerr=[rules[column] - rules[f"{column}_lo"], rules[f"{column}_hi"] - rules[column]],
            fmt="o",
            capsize=4,
        )
        ax.set_title(f"{label}\nby experiment (K = " + ", ".join(map(str, rules["K"])) + ")")
        ax.set_ylabel(label)
    fig.tight_layout()
    save_figure(fig, path)
