"""Sensitivity analyses: regression, lognormal fit and intervals on data with known answers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from dronego.sensitivity import (
    fit_lognormal,
    kept_routes,
    mean_interval,
    neighbour_rules,
    regress_coverage,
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
    walks = pd.DataFrame({"coverage": np.arange(100.0)})
    assert len(kept_routes(walks, 0.9)) == 10


def test_neighbour_rules_table():
    walks = pd.DataFrame(
        {
            "experiment": ["a"] * 4 + ["b"] * 4,
            "outcome": ["home", "home", "exhausted", "home", "home", "stalled", "trapped", "home"],
            "distance_m": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0],
            "coverage": [1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0],
        }
    )
    table = neighbour_rules(walks, {"a": 12, "b": 4}).set_index("experiment")
    assert list(table.index) == ["b", "a"]  # sorted by K
    assert table.loc["a", "feasible_share"] == 0.75 and table.loc["b", "feasible_share"] == 0.5
    assert table.loc["b", "mean_distance_m"] == 6.5
