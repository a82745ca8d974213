"""Regressions of coverage on alpha and beta, lognormal fits of the best routes' parameters,
and the neighbour-rule comparison (MODEL.md section 8)."""

import logging

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from scipy import stats

from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.sensitivity import fit_lognormal, kept_routes, neighbour_rules, regress_coverage
from dronego.walk.engine import lognormal_moments

setup_logging(snakemake.log[0])
log = logging.getLogger("fit_sensitivity")
experiments = snakemake.params.experiments
walks = pd.concat([pd.read_parquet(p) for p in snakemake.input], ignore_index=True)
walks["experiment"] = walks["experiment"].astype(str)
varying = [e for e, s in experiments.items() if s["model"] == "modified"]
regression, fits = [], []
for experiment in varying:
    mine = walks[walks["experiment"] == experiment]
    kept = kept_routes(mine, snakemake.params.quantile)
    for parameter in ("alpha", "beta"):
        regression.append({"experiment": experiment, **regress_coverage(mine, parameter)})
        prior = experiments[experiment][parameter]
        fits.append(
            {
                "experiment": experiment,
                "parameter": parameter,
                "prior_mean": prior["mean"],
                "prior_variance": prior["variance"],
                "coverage_threshold": float(kept["coverage"].min()),
                **fit_lognormal(kept[parameter].to_numpy()),
            }
        )
regression = pd.DataFrame(regression)
fits = pd.DataFrame(fits)
rules = neighbour_rules(walks, {e: s["K"] for e, s in experiments.items()})
rules.insert(2, "model", rules["experiment"].map(lambda e: experiments[e]["model"]))
for name, table in (("regression", regression), ("lognormal", fits), ("neighbours", rules)):
    with atomic_path(snakemake.output[name]) as tmp:
        table.round(6).to_csv(tmp, index=False)
for r in regression.itertuples():
    log.info(
        "%s: coverage = %.3f + %.3f %s (p %.3g), R^2 %.4f",
        r.experiment,
        r.intercept,
        r.slope,
        r.parameter,
        r.slope_p,
        r.r2,
    )
for f in fits.itertuples():
    log.info(
        "%s %s: kept %d, fitted mean %.3f variance %.3f (prior %.2f, %.2f), density R^2 "
        "%.3f, KS p %.3g",
        f.experiment,
        f.parameter,
        f.n,
        f.fitted_mean,
        f.fitted_variance,
        f.prior_mean,
        f.prior_variance,
        f.r2_density,
        f.ks_p,
    )

# Figure: regressions (top) and fits against the priors (bottom) of the first modified
# experiment, and the neighbour rules.
fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), dpi=110)
if varying:
    experiment = varying[0]
    mine = walks[walks["experiment"] == experiment]
    kept = kept_routes(mine, snakemake.params.quantile)
    for col, parameter in enumerate(("alpha", "beta")):
        ax = axes[0, col]
        sample = mine.sample(min(len(mine), 5000), random_state=0)
        ax.scatter(sample[parameter], sample["coverage"], s=3, alpha=0.3)
        r = regression[
            (regression["experiment"] == experiment) & (regression["parameter"] == parameter)
        ].iloc[0]
        xs = np.linspace(sample[parameter].min(), sample[parameter].max(), 50)
        ax.plot(
            xs,
            r["intercept"] + r["slope"] * xs,
            color="k",
            label=f"OLS slope {r['slope']:.2f}, R² {r['r2']:.3f}",
        )
        ax.set_xlabel(parameter)
        ax.set_ylabel("coverage")
        ax.set_title(f"{experiment}: coverage on {parameter}")
        ax.legend(fontsize=8)
        ax = axes[1, col]
        values = kept[parameter].to_numpy()
        ax.hist(values, bins=30, density=True, alpha=0.5, label="kept routes")
        f = fits[(fits["experiment"] == experiment) & (fits["parameter"] == parameter)].iloc[0]
        xs = np.linspace(max(values.min(), 1e-6), values.max(), 200)
        ax.plot(
            xs,
            stats.lognorm(f["sigma"], 0, np.exp(f["mu"])).pdf(xs),
            label=f"fit: mean {f['fitted_mean']:.2f}, var {f['fitted_variance']:.2f}",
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
            f"{parameter} of the routes in the top "
            f"{100 * (1 - snakemake.params.quantile):.0f} % by coverage"
        )
        ax.legend(fontsize=8)
for col, (column, label) in enumerate(
    (("feasible_share", "feasible share"), ("mean_coverage", "mean coverage"))
):
    ax = axes[col, 2]
    ax.errorbar(
        rules["experiment"],
        rules[column],
        yerr=[rules[column] - rules[f"{column}_lo"], rules[f"{column}_hi"] - rules[column]],
        fmt="o",
        capsize=4,
    )
    ax.set_title(f"{label} by experiment (K = " + ", ".join(map(str, rules["K"])) + ")")
    ax.set_ylabel(label)
fig.tight_layout()
with atomic_path(snakemake.output.figure) as tmp:
    fig.savefig(tmp, format="png")
