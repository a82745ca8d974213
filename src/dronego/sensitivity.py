"""Sensitivity analyses (MODEL.md section 8): regressions, lognormal fits, neighbour rules."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats


def regress_coverage(walks: pd.DataFrame, parameter: str) -> dict[str, float]:
    """OLS of coverage on one walker parameter (statsmodels): coefficients, standard
    errors, p-values and R^2. Returns NaNs when the parameter does not vary."""
    x = walks[parameter].to_numpy(float)
    y = walks["coverage"].to_numpy(float)
    out = {"parameter": parameter, "n": len(x)}
    if len(x) < 3 or np.ptp(x) == 0:
        return {
            **out,
            "intercept": np.nan,
            "slope": np.nan,
            "intercept_se": np.nan,
            "slope_se": np.nan,
            "intercept_p": np.nan,
            "slope_p": np.nan,
            "r2": np.nan,
        }
    fit = sm.OLS(y, sm.add_constant(x)).fit()
    return {
        **out,
        "intercept": fit.params[0],
        "slope": fit.params[1],
        "intercept_se": fit.bse[0],
        "slope_se": fit.bse[1],
        "intercept_p": fit.pvalues[0],
        "slope_p": fit.pvalues[1],
        "r2": fit.rsquared,
    }


def fit_lognormal(values: np.ndarray, bins: int = 30) -> dict[str, float]:
    """Lognormal fit (scipy.stats, location 0) of positive values: fitted mean and variance,
    R^2 of the fitted density against the histogram, and a Kolmogorov-Smirnov test."""
    values = np.asarray(values, float)
    values = values[values > 0]
    if len(values) < 5 or np.ptp(values) == 0:
        return {
            "n": len(values),
            "mean": float(np.mean(values)) if len(values) else np.nan,
            "variance": np.nan,
            "fitted_mean": np.nan,
            "fitted_variance": np.nan,
            "sigma": np.nan,
            "mu": np.nan,
            "r2_density": np.nan,
            "ks_statistic": np.nan,
            "ks_p": np.nan,
        }
    shape, _, scale = stats.lognorm.fit(values, floc=0)
    law = stats.lognorm(shape, 0, scale)
    density, edges = np.histogram(values, bins=bins, density=True)
    centres = (edges[:-1] + edges[1:]) / 2
    fitted = law.pdf(centres)
    residual = ((density - fitted) ** 2).sum()
    total = ((density - density.mean()) ** 2).sum()
    ks = stats.kstest(values, law.cdf)
    return {
        "n": len(values),
        "mean": float(values.mean()),
        "variance": float(values.var(ddof=1)),
        "fitted_mean": float(law.mean()),
        "fitted_variance": float(law.var()),
        "sigma": float(shape),
        "mu": float(math.log(scale)),
        "r2_density": float(1 - residual / total) if total > 0 else np.nan,
        "ks_statistic": float(ks.statistic),
        "ks_p": float(ks.pvalue),
    }


def kept_routes(walks: pd.DataFrame, quantile: float) -> pd.DataFrame:
    """Walks whose coverage is at or above the ``quantile`` of all coverages."""
    threshold = walks["coverage"].quantile(quantile)
    return walks[walks["coverage"] >= threshold]


def mean_interval(values: np.ndarray) -> tuple[float, float, float]:
    """Mean with its 95 % t interval."""
    values = np.asarray(values, float)
    mean = float(values.mean())
    if len(values) < 2:
        return mean, np.nan, np.nan
    half = stats.t.ppf(0.975, len(values) - 1) * values.std(ddof=1) / math.sqrt(len(values))
    return mean, mean - half, mean + half


def share_interval(hits: int, n: int) -> tuple[float, float, float]:
    """Share with its 95 % Wilson interval."""
    if n == 0:
        return np.nan, np.nan, np.nan
    p = hits / n
    z = 1.959963984540054
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return p, centre - half, centre + half


def neighbour_rules(walks: pd.DataFrame, k_of: dict[str, int]) -> pd.DataFrame:
    """Per experiment (with its K): feasible share, mean distance (m) and mean coverage,
    each with a 95 % interval."""
    rows = []
    for experiment, group in walks.groupby("experiment", observed=True):
        share = share_interval(int((group["outcome"] == "home").sum()), len(group))
        distance = mean_interval(group["distance_m"])
        coverage = mean_interval(group["coverage"])
        rows.append(
            {
                "experiment": experiment,
                "K": k_of[experiment],
                "walkers": len(group),
                "feasible_share": share[0],
                "feasible_share_lo": share[1],
                "feasible_share_hi": share[2],
                "mean_distance_m": distance[0],
                "mean_distance_lo": distance[1],
                "mean_distance_hi": distance[2],
                "mean_coverage": coverage[0],
                "mean_coverage_lo": coverage[1],
                "mean_coverage_hi": coverage[2],
            }
        )
    return pd.DataFrame(rows).sort_values(["K", "experiment"]).reset_index(drop=True)
