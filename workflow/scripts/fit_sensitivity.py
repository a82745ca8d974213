"""Regressions of coverage on alpha and beta, lognormal fits of the best routes' parameters,
and the neighbour-rule comparison (docs/model.md section 8), on the feasible routes."""

import logging

import pandas as pd

from dronego.analysis.sensitivity import (
    FEASIBLE,
    kept_routes,
    lognormal_fits,
    neighbour_rules,
    population,
    regressions,
)
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.plots.sensitivity import plot_sensitivity


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("fit_sensitivity")
    experiments = snakemake.params.experiments
    quantile = snakemake.params.quantile
    walks = pd.concat([pd.read_parquet(p) for p in snakemake.input], ignore_index=True)
    walks["experiment"] = walks["experiment"].astype(str)
    varying = [e for e, s in experiments.items() if s["model"] == "modified"]
    regression = regressions(walks, varying)
    fits = lognormal_fits(walks, {e: experiments[e] for e in varying}, quantile)
    rules = neighbour_rules(walks, {e: s["K"] for e, s in experiments.items()})
    rules.insert(2, "model", rules["experiment"].map(lambda e: experiments[e]["model"]))
    for name, table in (("regression", regression), ("lognormal", fits), ("neighbours", rules)):
        with atomic_path(snakemake.output[name]) as tmp:
            table.round(6).to_csv(tmp, index=False)
    for r in regression.itertuples():
        log.info(
            "%s (%s, n %d): coverage = %.3f + %.3f %s (p %.3g), R^2 %.4f",
            r.experiment,
            r.population,
            r.n,
            r.intercept,
            r.slope,
            r.parameter,
            r.slope_p,
            r.r2,
        )
    for f in fits.itertuples():
        log.info(
            "%s %s (%s, coverage >= %.2f): kept %d, fitted mean %.3f variance %.3f (prior "
            "%.2f, %.2f), density R^2 %.3f, Lilliefors p %.3g (uncorrected KS p %.3g)",
            f.experiment,
            f.parameter,
            f.population,
            f.coverage_threshold,
            f.n,
            f.fitted_mean,
            f.fitted_variance,
            f.prior_mean,
            f.prior_variance,
            f.r2_density,
            f.lilliefors_p,
            f.ks_p,
        )
    shown = varying[0] if varying else None
    mine = walks[walks["experiment"] == shown]
    plot_sensitivity(
        population(mine, FEASIBLE),
        kept_routes(mine, quantile),
        regression,
        fits,
        rules,
        shown,
        snakemake.output.figure,
    )


main(snakemake)
