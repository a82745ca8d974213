"""Gather the trade-offs (docs/model.md section 14): every container mix's row, each base's
recommended mix beside the paper's fill, and the k comparison
(:func:`dronego.tradeoff.run.run_summary`)."""

from dronego.logs import setup_logging
from dronego.tradeoff.run import run_summary
from dronego.tradeoff.settings import TradeoffSettings


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, output = snakemake.input, snakemake.output
    run_summary(
        list(inputs.mixes),
        list(inputs.bases_k),
        TradeoffSettings.from_config(snakemake.params.tradeoff),
        output.container_mix,
        output.recommendation,
        output.bases_k,
    )


main(snakemake)
