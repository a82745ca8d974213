"""Fly one container mix of one base (docs/model.md section 14): its deliveries and the
campaign of its reconnaissance drones, the other bases at the paper's fill, on the sweep's
pools (:func:`dronego.tradeoff.run.run_mix`)."""

from dronego.fleet.tables import read_fleet
from dronego.logs import setup_logging
from dronego.tradeoff.run import SystemInputs, run_mix, system_settings


def main(snakemake) -> None:
    setup_logging(snakemake.log[0])
    inputs, wildcards = snakemake.input, snakemake.wildcards
    fleet = read_fleet(inputs.drones, inputs.bays, inputs.packages, inputs.container)
    delivery, campaign = system_settings(snakemake.params, fleet)
    run_mix(
        int(wildcards.base),
        int(wildcards.mix),
        inputs.mixes,
        inputs.paper_fleet,
        inputs.bases,
        inputs.assignment,
        list(inputs.pools),
        SystemInputs(inputs.field, inputs.destinations, inputs.splits, list(inputs.filmed)),
        fleet,
        delivery,
        campaign,
        snakemake.output.row,
    )


main(snakemake)
