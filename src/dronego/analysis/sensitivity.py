"""Sensitivity analyses (docs/model.md section 8): regressions, lognormal fits, neighbour rules."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats
from statsmodels.stats.diagnostic import lilliefors

from dronego.walk.batch import TRIVIAL_MOVES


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
    R^2 of the fitted density against the histogram, and goodness-of-fit tests.

    ``ks_p`` is the plain Kolmogorov-Smirnov p-value against the fitted law: too optimistic,
    because the law's parameters are fitted on the same values. ``lilliefors_p`` corrects it:
    a lognormal with location 0 is a normal law of log(values), and the KS distance is
    invariant under that monotone map, so Lilliefors' test of normality on log(values)
    (statsmodels, p-values from its simulated table, bounded to [0.001, 0.99]) is the KS test
    with estimated parameters."""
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
            "lilliefors_statistic": np.nan,
            "lilliefors_p": np.nan,
        }
    shape, _, scale = stats.lognorm.fit(values, floc=0)
    law = stats.lognorm(shape, 0, scale)
    density, edges = np.histogram(values, bins=bins, density=True)
    centres = (edges[:-1] + edges[1:]) / 2
    fitted = law.pdf(centres)
    residual = ((density - fitted) ** 2).sum()
    total = ((density - density.mean()) ** 2).sum()
    ks = stats.kstest(values, law.cdf)
    lf_statistic, lf_p = lilliefors(np.log(values), dist="norm", pvalmethod="table")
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
        "lilliefors_statistic": float(lf_statistic),
        "lilliefors_p": float(lf_p),
    }


#: The populations of the sensitivity tables (docs/model.md section 8): the paper's "routes" are
#: flights that come home; all walkers is only ever a second, labelled population.
FEASIBLE = "feasible routes"
ALL_WALKERS = "all walkers"


def population(walks: pd.DataFrame, name: str) -> pd.DataFrame:
    """The walkers of population ``name``: :data:`FEASIBLE` (outcome home) or
    :data:`ALL_WALKERS`."""
    if name == FEASIBLE:
        return walks[walks["outcome"] == "home"]
    if name == ALL_WALKERS:
        return walks
    raise ValueError(f"unknown population {name!r}: expected {FEASIBLE!r} or {ALL_WALKERS!r}")


def kept_routes(walks: pd.DataFrame, quantile: float) -> pd.DataFrame:
    """Feasible routes (outcome home) whose coverage is at or above the ``quantile`` of the
    feasible routes' coverage (docs/model.md section 8)."""
    feasible = population(walks, FEASIBLE)
    if feasible.empty:
        return feasible
    threshold = feasible["coverage"].quantile(quantile)
    return feasible[feasible["coverage"] >= threshold]


def mean_interval(values: np.ndarray) -> tuple[float, float, float]:
    """Mean with its 95 % t interval (NaNs when there is no value)."""
    values = np.asarray(values, float)
    if len(values) == 0:
        return np.nan, np.nan, np.nan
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
    """Per experiment (with its K), docs/model.md section 8: the feasible share of all walkers; of
    the feasible routes (outcome home) the mean distance (m) and mean coverage, each with a
    95 % interval, the share of trivial routes (at most :data:`TRIVIAL_MOVES` moves) with its
    interval and the median distance (m); and, as a second, labelled population, the mean
    distance and coverage of all walkers."""
    rows = []
    for experiment, group in walks.groupby("experiment", observed=True):
        feasible = population(group, FEASIBLE)
        share = share_interval(len(feasible), len(group))
        trivial = share_interval(int((feasible["moves"] <= TRIVIAL_MOVES).sum()), len(feasible))
        distance = mean_interval(feasible["distance_m"])
        coverage = mean_interval(feasible["coverage"])
        rows.append(
            {
                "experiment": experiment,
                "K": k_of[experiment],
                "walkers": len(group),
                "feasible_routes": len(feasible),
                "feasible_share": share[0],
                "feasible_share_lo": share[1],
                "feasible_share_hi": share[2],
                "trivial_share_feasible": trivial[0],
                "trivial_share_feasible_lo": trivial[1],
                "trivial_share_feasible_hi": trivial[2],
                "median_distance_feasible_m": float(feasible["distance_m"].median()),
                "mean_distance_feasible_m": distance[0],
                "mean_distance_feasible_lo": distance[1],
                "mean_distance_feasible_hi": distance[2],
                "mean_coverage_feasible": coverage[0],
                "mean_coverage_feasible_lo": coverage[1],
                "mean_coverage_feasible_hi": coverage[2],
                "mean_distance_all_m": float(group["distance_m"].mean()),
                "mean_coverage_all": float(group["coverage"].mean()),
            }
        )
    return pd.DataFrame(rows).sort_values(["K", "experiment"]).reset_index(drop=True)


def regressions(walks: pd.DataFrame, experiments: Sequence[str]) -> pd.DataFrame:
    """OLS of coverage on alpha and on beta per experiment, on the feasible routes and, as a
    second labelled population, on all walkers (column ``population``)."""
    rows = []
    for experiment in experiments:
        mine = walks[walks["experiment"] == experiment]
        for name in (FEASIBLE, ALL_WALKERS):
            for parameter in ("alpha", "beta"):
                rows.append(
                    {
                        "experiment": experiment,
                        "population": name,
                        **regress_coverage(population(mine, name), parameter),
                    }
                )
    return pd.DataFrame(rows)


def lognormal_fits(
    walks: pd.DataFrame, priors: Mapping[str, Mapping[str, Mapping[str, float]]], quantile: float
) -> pd.DataFrame:
    """Lognormal fits of the alpha and beta of the kept routes (:func:`kept_routes`: the
    feasible routes at or above the ``quantile`` of the feasible coverage) per experiment of
    ``priors`` (``{experiment: {parameter: {mean, variance}}}``), beside the priors."""
    rows = []
    for experiment, prior in priors.items():
        kept = kept_routes(walks[walks["experiment"] == experiment], quantile)
        for parameter in ("alpha", "beta"):
            rows.append(
                {
                    "experiment": experiment,
                    "population": FEASIBLE,
                    "parameter": parameter,
                    "prior_mean": prior[parameter]["mean"],
                    "prior_variance": prior[parameter]["variance"],
                    "coverage_quantile": quantile,
                    "coverage_threshold": float(kept["coverage"].min()) if len(kept) else np.nan,
                    **fit_lognormal(kept[parameter].to_numpy()),
                }
            )
    return pd.DataFrame(rows)
