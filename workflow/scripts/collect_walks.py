"""Gather the shards of one experiment: one per-walker table and a summary per base."""

import logging

from dronego.files import atomic_path
from dronego.logs import setup_logging
from dronego.routes.tables import read_walks
from dronego.walk.batch import summarise, summary_log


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
    for level, text in summary_log(summary, snakemake.params.mfd_km):
        log.log(level, "%s", text)


main(snakemake)
