"""Pack every base's container mixes (docs/model.md section 14): the paper's fill, then
tradeoff.step_drones more flying reconnaissance drones a step, down to the stock floor
(:func:`dronego.tradeoff.run.run_mixes`)."""

from dronego.fleet.base_settings import BaseSettings
from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.tradeoff.run import run_mixes
from dronego.tradeoff.settings import TradeoffSettings


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, params, output = snakemake.input, snakemake.params, snakemake.output
    run_mixes(
        inputs.bases,
        inputs.assignment,
        inputs.splits,
        inputs.destinations,
        read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container),
        BaseSettings(**params.reach),
        TradeoffSettings.from_config(params.tradeoff),
        params.spares_factor,
        params.tethered_per_base,
        output.mixes,
        output.packed_items,
        output.paper_fleet,
    )


main(snakemake)
