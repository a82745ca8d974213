"""Sensitivity analyses: regression, lognormal fit and intervals on data with known answers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from dronego.analysis.sensitivity import (
    ALL_WALKERS,
    FEASIBLE,
    fit_lognormal,
    kept_routes,
    lognormal_fits,
    mean_interval,
    neighbour_rules,
    regress_coverage,
    regressions,
    share_interval,
)
from dronego.walk.engine import lognormal_moments


def test_regression_recovers_a_known_slope():
    rng = np.random.default_rng(0)
    alpha = rng.uniform(0, 2, 5000)
    walks = pd.DataFrame(
        {
            "alpha": alpha,
            "beta": np.full(5000, 0.3),
            "coverage": 3.0 + 2.0 * alpha + rng.normal(0, 0.5, 5000),
        }
    )
    fit = regress_coverage(walks, "alpha")
    assert fit["slope"] == pytest.approx(2.0, abs=0.05)
    assert fit["intercept"] == pytest.approx(3.0, abs=0.05)
    assert fit["slope_p"] < 1e-10 and fit["r2"] == pytest.approx(4 / 3 / (4 / 3 + 0.25), abs=0.02)
    assert math.isnan(regress_coverage(walks, "beta")["slope"])  # a fixed parameter


def test_lognormal_fit_recovers_mean_and_variance():
    mu, sigma = lognormal_moments(0.5, 0.05)
    values = np.random.default_rng(1).lognormal(mu, sigma, 20000)
    fit = fit_lognormal(values)
    assert fit["fitted_mean"] == pytest.approx(0.5, rel=0.02)
    assert fit["fitted_variance"] == pytest.approx(0.05, rel=0.05)
    assert fit["r2_density"] > 0.95 and fit["ks_p"] > 0.01
    uniform = fit_lognormal(np.random.default_rng(2).uniform(0.1, 1.0, 20000))
    assert uniform["ks_p"] < 1e-6  # not lognormal


def test_intervals_and_kept_routes():
    p, lo, hi = share_interval(50, 100)
    assert (
        p == 0.5 and lo == pytest.approx(0.4038, abs=1e-3) and hi == pytest.approx(0.5962, abs=1e-3)
    )
    mean, lo, hi = mean_interval(np.array([1.0, 2.0, 3.0, 4.0]))
    assert mean == 2.5 and lo == pytest.approx(2.5 - 3.182446 * 1.290994 / 2, rel=1e-5)
    walks = pd.DataFrame({"coverage": np.arange(100.0), "outcome": "home"})
    assert len(kept_routes(walks, 0.9)) == 10


def test_kept_routes_are_feasible_routes_above_the_feasible_quantile():
    # 100 feasible routes with coverage 0..99 and 100 exhausted walkers with coverage 1000+:
    # the exhausted ones never count, and the threshold is the feasible routes' quantile.
    walks = pd.DataFrame(
        {
            "coverage": np.concatenate([np.arange(100.0), 1000 + np.arange(100.0)]),
            "outcome": ["home"] * 100 + ["exhausted"] * 100,
        }
    )
    kept = kept_routes(walks, 0.9)
    assert set(kept["outcome"]) == {"home"}
    assert sorted(kept["coverage"]) == [float(v) for v in range(90, 100)]


def test_regressions_and_fits_use_the_feasible_routes():
    # Feasible routes: coverage falls with beta; exhausted walkers: high coverage at high beta.
    # All walkers together show the opposite sign, so a mixed population is caught.
    rng = np.random.default_rng(3)
    n = 4000
    beta = rng.lognormal(*lognormal_moments(0.5, 0.05), size=2 * n)
    alpha = rng.lognormal(*lognormal_moments(0.5, 0.7), size=2 * n)
    home = np.arange(2 * n) < n
    coverage = np.where(home, 10 - 4 * beta, 10 + 60 * beta) + rng.normal(0, 0.001, 2 * n)
    walks = pd.DataFrame(
        {
            "experiment": "m",
            "alpha": alpha,
            "beta": beta,
            "coverage": coverage,
            "outcome": np.where(home, "home", "exhausted"),
        }
    )
    table = regressions(walks, ["m"]).set_index(["population", "parameter"])
    assert table.loc[(FEASIBLE, "beta"), "n"] == n
    assert table.loc[(FEASIBLE, "beta"), "slope"] == pytest.approx(-4.0, abs=0.2)
    assert table.loc[(ALL_WALKERS, "beta"), "n"] == 2 * n
    assert table.loc[(ALL_WALKERS, "beta"), "slope"] > 10
    prior = {"alpha": {"mean": 0.5, "variance": 0.7}, "beta": {"mean": 0.5, "variance": 0.05}}
    fits = lognormal_fits(walks, {"m": prior}, 0.9).set_index("parameter")
    # The kept routes are the feasible routes of highest coverage, i.e. those of lowest beta.
    feasible_beta = beta[home]
    expected = np.sort(feasible_beta)[: len(feasible_beta) - int(0.9 * len(feasible_beta))]
    assert fits.loc["beta", "n"] == pytest.approx(len(expected), abs=2)
    assert fits.loc["beta", "mean"] == pytest.approx(expected.mean(), rel=0.01)
    assert fits.loc["beta", "population"] == FEASIBLE


def test_lilliefors_p_value_is_calibrated_where_the_plain_ks_is_not():
    # On truly lognormal samples the p-value of a test with fitted parameters must be about
    # uniform: about 20 % of samples below 0.2. The plain KS p-value against the fitted law
    # is far too optimistic (it almost never rejects).
    rng = np.random.default_rng(5)
    fits = [fit_lognormal(rng.lognormal(-1.0, 0.5, 60)) for _ in range(400)]
    corrected = np.mean([f["lilliefors_p"] < 0.2 for f in fits])
    plain = np.mean([f["ks_p"] < 0.2 for f in fits])
    assert 0.12 < corrected < 0.28
    assert plain < 0.05
    # and it detects a law that is not lognormal
    assert fit_lognormal(rng.uniform(0.1, 1.0, 2000))["lilliefors_p"] <= 0.001


def test_neighbour_rules_table():
    walks = pd.DataFrame(
        {
            "experiment": ["a"] * 4 + ["b"] * 4,
            "outcome": ["home", "home", "exhausted", "home", "home", "stalled", "trapped", "home"],
            "moves": [2, 6, 9, 1, 4, 9, 9, 2],
            "distance_m": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
            "coverage": [1.0, 1.0, 9.0, 4.0, 2.0, 20.0, 30.0, 4.0],
        }
    )
    table = neighbour_rules(walks, {"a": 12, "b": 4}).set_index("experiment")
    assert list(table.index) == ["b", "a"]  # sorted by K
    assert table.loc["a", "feasible_share"] == 0.75 and table.loc["b", "feasible_share"] == 0.5
    # distance and coverage of the feasible routes only: a = walkers 1, 2, 4; b = 5, 8
    assert table.loc["a", "mean_distance_feasible_m"] == pytest.approx(7 / 3)
    assert table.loc["a", "mean_coverage_feasible"] == 2.0
    assert table.loc["b", "mean_distance_feasible_m"] == 6.5
    assert table.loc["b", "mean_coverage_feasible"] == 3.0
    assert table.loc["a", "median_distance_feasible_m"] == 2.0
    assert table.loc["a", "trivial_share_feasible"] == pytest.approx(2 / 3)  # 2 and 1 moves
    assert table.loc["b", "trivial_share_feasible"] == 0.5
    assert table.loc["b", "mean_coverage_all"] == 14.0  # the labelled second population
