"""Draw the trade-offs' figures (docs/model.md section 14): per base, the hours to
tradeoff.target of its reach against the days of stock of every container mix
(:func:`dronego.plots.tradeoffs.container_mix_figures`), and per number of bases k the hours to
the targets, the share filmed and the destinations out of reach
(:func:`dronego.plots.tradeoffs.plot_bases_k`)."""

import logging

import pandas as pd

from dronego.logs import setup_logging
from dronego.plots.tradeoffs import container_mix_figures, plot_bases_k


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    i, params, out = snakemake.input, snakemake.params, snakemake.output
    written = container_mix_figures(
        pd.read_csv(i.container_mix),
        float(params.target),
        float(params.floor_days),
        float(params.hours),
        out.mix_figures,
    )
    plot_bases_k(pd.read_csv(i.bases_k), [float(t) for t in params.targets], out.k_figure)
    logging.getLogger("plot_tradeoffs").info(
        "%d container-mix figures written to %s, the bases-k figure to %s",
        len(written),
        out.mix_figures,
        out.k_figure,
    )


main(snakemake)
