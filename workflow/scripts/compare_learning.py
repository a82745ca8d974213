"""Compare the second batches of every base with and without experience learning."""

import logging

import pandas as pd

from dronego.analysis.learning import compare_bases
from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.plots.learning import plot_learning
from dronego.routes.tables import read_walks


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("compare_learning")
    walks = read_walks(snakemake.input.walks)
    history = pd.concat([pd.read_csv(p) for p in snakemake.input.training], ignore_index=True)
    comparison = compare_bases(walks, snakemake.params.seed)
    for row in comparison.itertuples():
        log.info(
            "base %s (%s): feasible share %.3f; feasible routes: mean coverage %.2f, "
            "top-10 %.2f [%.2f, %.2f]; paired coverage difference of the walkers feasible "
            "in both %.2f [%.2f, %.2f] (%d walkers), of all walkers %.2f [%.2f, %.2f]",
            row.base,
            row.learning,
            row.feasible_share,
            row.mean_coverage_feasible,
            row.top10_coverage_feasible,
            row.top10_coverage_feasible_lo,
            row.top10_coverage_feasible_hi,
            row.paired_coverage_difference_feasible,
            row.paired_coverage_difference_feasible_lo,
            row.paired_coverage_difference_feasible_hi,
            row.paired_feasible_walkers,
            row.paired_coverage_difference_all,
            row.paired_coverage_difference_all_lo,
            row.paired_coverage_difference_all_hi,
        )
    with atomic_path(snakemake.output.comparison) as tmp:
        comparison.to_csv(tmp, index=False)
    plot_learning(comparison, history, walks, snakemake.output.figure, snakemake.params.name)


main(snakemake)
