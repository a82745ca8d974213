"""Gather the shards of one experiment: one per-walker table and a summary per base."""

import logging

from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.routes.tables import read_walks
from dronego.walk.batch import TRIVIAL_MOVES, summarise


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    log = logging.getLogger("collect_walks")
    walks = read_walks(snakemake.input)
    walks = walks.sort_values(["base", "walker"]).reset_index(drop=True)
    summary = summarise(walks)
    with atomic_path(snakemake.output.walks) as tmp:
        walks.to_parquet(tmp, index=False)
    with atomic_path(snakemake.output.summary) as tmp:
        summary.round(6).to_csv(tmp, index=False)
    for row in summary.itertuples():
        log.info(
            "%s base %s: %d walkers, feasible share %.3f; feasible routes: %.1f %% trivial "
            "(<= %d moves), median distance %.0f m, mean coverage %.2f, best %.2f",
            row.experiment,
            row.base,
            row.walkers,
            row.feasible_share,
            100 * row.trivial_share_feasible,
            TRIVIAL_MOVES,
            row.median_distance_feasible_m,
            row.mean_coverage_feasible,
            row.best_coverage_feasible,
        )


main(snakemake)
